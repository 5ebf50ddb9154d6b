#!/bin/sh
# Compiler launcher of the instantiation check (test/core/CMakeLists.txt). The compile command it
# is given carries -fsyntax-only, so the compiler writes the dependency file but no object; an
# empty object file is then left where the build tool expects one, so that the step counts as
# done until a source or header changes.
set -e
"$@"
object=
previous=
for argument in "$@"; do
  [ "$previous" = "-o" ] && object="$argument"
  previous="$argument"
done
[ -n "$object" ] && : >"$object"
