# The type stubs (apfc/__init__.pyi) name exactly the public API of the module, and the package
# carries them (py.typed) beside the compiled module.
import ast
import os

import apfc


def stub_tree():
    path = os.path.join(os.path.dirname(apfc.__file__), "__init__.pyi")
    assert os.path.exists(os.path.join(os.path.dirname(apfc.__file__), "py.typed"))
    with open(path) as f:
        return ast.parse(f.read())


def test_stubs_match_the_module():
    tree = stub_tree()
    classes = [n for n in tree.body if isinstance(n, ast.ClassDef)]
    functions = [n.name for n in tree.body if isinstance(n, ast.FunctionDef)]
    assert sorted(c.name for c in classes) == sorted(
        n for n in apfc.__all__ if isinstance(getattr(apfc, n), type))
    assert sorted(functions) == ["load_scenario", "run"]
    for node in classes:
        cls = getattr(apfc, node.name)
        stubbed = {n.name for n in node.body if isinstance(n, ast.FunctionDef)}
        stubbed |= {n.target.id for n in node.body if isinstance(n, ast.AnnAssign)}
        public = {n for n in dir(cls) if not n.startswith("_")}
        assert stubbed == public, node.name


def test_everything_public_has_a_docstring():
    for name in apfc.__all__:
        obj = getattr(apfc, name)
        if name == "__version__":
            continue
        assert obj.__doc__, name
        if isinstance(obj, type):
            for attr in dir(obj):
                if not attr.startswith("_"):
                    assert getattr(obj, attr).__doc__, "%s.%s" % (name, attr)
