# Tests of the io component.
