# Tests of the identify component.
