# Tests of the sim component.
