"""The type stubs describe the extension module: every public name and method is in _core.pyi,
with the defaults the extension binds."""
import ast
import pathlib

import jaia_aie
from jaia_aie import _core

STUB = pathlib.Path(jaia_aie.__file__).with_name("_core.pyi")


def stub_names():
    tree = ast.parse(STUB.read_text())
    names = {}
    for node in tree.body:
        if isinstance(node, ast.ClassDef):
            names[node.name] = {n.name for n in node.body if isinstance(n, ast.FunctionDef)} | {
                n.target.id for n in node.body if isinstance(n, ast.AnnAssign)}
        elif isinstance(node, ast.FunctionDef):
            names[node.name] = set()
        elif isinstance(node, ast.AnnAssign):
            names[node.target.id] = set()
    return names


def test_stubs_cover_the_module():
    stubs = stub_names()
    for name in (n for n in dir(_core) if not n.startswith("_")):
        assert name in stubs, f"_core.{name} missing from _core.pyi"
        member = getattr(_core, name)
        if isinstance(member, type) and name != "InputError":
            # The compass-bias variant is typed as a subclass of NavigationFilter.
            declared = stubs[name] | (stubs["NavigationFilter"]
                                      if name.startswith("NavigationFilter") else set())
            for attribute in (a for a in vars(member) if not a.startswith("_")):
                assert attribute in declared, f"_core.{name}.{attribute} missing from _core.pyi"


def _parameters(signature: str):
    """The parameter list of one of nanobind's signatures ("def f(a: T = \\0, ...) -> R"), split
    at its top-level commas (types such as Dict[str, Any] hold commas of their own)."""
    start = signature.index("(") + 1
    depth, part, parts = 0, "", []
    for char in signature[start:]:
        if char in "([{":
            depth += 1
        elif char in ")]}":
            if depth == 0:
                break
            depth -= 1
        if char == "," and depth == 0:
            parts.append(part.strip())
            part = ""
        else:
            part += char
    return [p for p in parts + [part.strip()] if p]


def extension_defaults(function):
    """{parameter: [its default in each overload that has one]} from the bound function's own
    signatures (nanobind's __nb_signature__: the text with \\N for the N-th default, the doc,
    the defaults). A Python wrapper (functools.wraps) is followed to the bound function."""
    function = getattr(function, "__wrapped__", function)
    defaults = {}
    for text, _, values in function.__nb_signature__:
        for parameter in _parameters(text):
            name, _, default = parameter.partition(" = ")
            if default.startswith("\\"):
                defaults.setdefault(name.split(":")[0].strip(), []).append(
                    values[int(default[1:])])
    return defaults


def stub_functions():
    """(owner name or None, function) for every function the stub declares, overloads each."""
    tree = ast.parse(STUB.read_text())
    for node in tree.body:
        if isinstance(node, ast.ClassDef):
            for member in node.body:
                if isinstance(member, ast.FunctionDef):
                    yield node.name, member
        elif isinstance(node, ast.FunctionDef):
            yield None, node


def test_stub_defaults_are_the_extensions():
    """A default written in the stub (0.546 for preset's step_s, whose home is
    include/jaia_aie/grid_defaults.hpp) is the one the extension binds: a changed constant or
    binding fails here, naming the stub's line. `...` claims no value; every default the
    extension has is written in the stub (as a value or `...`)."""
    checked = 0
    for owner, node in stub_functions():
        function = getattr(getattr(_core, owner) if owner else _core, node.name)
        if not hasattr(getattr(function, "__wrapped__", function), "__nb_signature__"):
            continue  # not a bound function (e.g. the exception's constructor)
        bound = extension_defaults(function)
        arguments = node.args.posonlyargs + node.args.args
        written = dict(zip([a.arg for a in arguments][len(arguments) - len(node.args.defaults):],
                           node.args.defaults))
        written.update((a.arg, d) for a, d in zip(node.args.kwonlyargs, node.args.kw_defaults)
                       if d is not None)
        where = f"_core.pyi:{node.lineno}: {owner + '.' if owner else ''}{node.name}"
        for name, expression in written.items():
            assert name in bound, f"{where}: {name} has a default in the stub, none bound"
            if isinstance(expression, ast.Constant) and expression.value is Ellipsis:
                continue
            value = ast.literal_eval(expression)
            assert any(type(value) is type(b) and value == b for b in bound[name]), (
                f"{where}: {name} = {value!r} in the stub, the extension binds {bound[name]}")
            checked += 1
        if len([n for o, n in stub_functions() if (o, n.name) == (owner, node.name)]) == 1:
            missing = set(bound) - set(written)
            assert not missing, f"{where}: the extension's defaults of {missing} not in the stub"
    assert checked >= 3  # preset's step_s of the three filters at least
