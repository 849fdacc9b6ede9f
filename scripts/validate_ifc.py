#!/usr/bin/env python3
"""Validates IFC files as `python -m ifcopenshell.validate --rules FILE` does, many per process.

Usage: validate_ifc.py FILE.ifc [FILE.ifc ...]

`ifcopenshell.validate` compiles the schema's EXPRESS rules again for every file (about ten
seconds each); this script calls the same `ifcopenshell.validate.validate(file, logger,
express_rules=True)` on every file, with the compiled rules kept from the first file on (the
source, the assert rewriting and the code are the library's own, only not redone). It also makes
the shape of every product that has a representation with ifcopenshell.geom, which the rules do
not check: a product whose shape cannot be made is an error here.

Prints one line per file with its errors, then `N files, E errors`; exits 1 when E > 0.
"""
import ast
import logging
import sys

import _pytest.assertion.rewrite as rewrite
import ifcopenshell
import ifcopenshell.express.rule_executor as rule_executor
import ifcopenshell.geom
import ifcopenshell.validate

# Keep the compiled rules: rule_executor.run parses, rewrites and compiles the same source for
# every file. The parse hands back the source itself once it has been compiled, the rewriting
# skips it, and compile returns the code kept for it.
_compiled = {}
_last_source = [None]
_compile = compile
_rewrite = rewrite.rewrite_asserts


class _CachedAst:
    def __getattr__(self, name):
        return getattr(ast, name)

    def parse(self, source, *args, **kwargs):
        _last_source[0] = source
        if source in _compiled:
            return source
        return ast.parse(source, *args, **kwargs)


def _cached_rewrite(mod, *args, **kwargs):
    if isinstance(mod, str):
        return None
    return _rewrite(mod, *args, **kwargs)


def _cached_compile(tree, *args, **kwargs):
    if isinstance(tree, str):
        return _compiled[tree]
    code = _compile(tree, *args, **kwargs)
    if _last_source[0] is not None:
        _compiled[_last_source[0]] = code
    return code


rule_executor.ast = _CachedAst()
rule_executor.compile = _cached_compile
rewrite.rewrite_asserts = _cached_rewrite


def check(path):
    logger = logging.getLogger(f"validate:{path}")
    logger.propagate = False
    handler = ifcopenshell.validate.LogDetectionHandler()
    logger.addHandler(handler)
    logger.setLevel(logging.DEBUG)
    messages = []

    class Keep(logging.Handler):
        def emit(self, record):
            if record.levelno >= logging.ERROR:
                messages.append(record.getMessage())

    logger.addHandler(Keep())
    ifcopenshell.validate.validate(path, logger, True)
    errors = handler.count
    f = ifcopenshell.open(path)
    settings = ifcopenshell.geom.settings()
    for p in f.by_type("IfcProduct"):
        if p.Representation is None:
            continue
        try:
            ifcopenshell.geom.create_shape(settings, p)
        except Exception as e:  # the geometry kernel's own errors
            errors += 1
            messages.append(f"{p.is_a()} {p.Name}: no shape: {e}")
    return errors, messages


def main(paths):
    if not paths:
        print(__doc__)
        return 2
    total = 0
    for path in paths:
        errors, messages = check(path)
        total += errors
        print(f"{'ok' if errors == 0 else 'FAILED'} {path}: {errors} errors")
        for m in messages[:5]:
            print("    " + m.replace("\n", "\n    "))
    print(f"{len(paths)} files, {total} errors")
    return 1 if total else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
