"""The optional compiled build (docs/performance.md, "Compiled build").

pyproject.toml holds the package's metadata; this file only adds the extension modules:
the controller core's hot modules and the simulator's loop, compiled by Cython from the
very same `.py` files (pure-Python mode; the `.pxd` files beside some of them declare C
types for their classes).  The `.py` files stay what runs on MicroPython and what the
pure-Python fallback imports.

Every path falls back to pure Python, module by module:

* `CONRO_PURE=1` in the environment: nothing is compiled;
* Cython cannot be imported (it is in `[build-system] requires`, so pip's isolated build
  has it; `--no-build-isolation` without it does not): nothing is compiled;
* a module that fails to compile or link (no C compiler, missing Python headers) is left
  out with a warning, and its `.py` file is imported instead.

`conro.compiled()` says which modules are compiled in the installed package.
"""

import os
import sys

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext
from setuptools.errors import CCompilerError, CompileError, ExecError, PlatformError

# The modules compiled: the controller core's hot path (the probing tick and pulse, the
# handshake, frames, the negotiation) and the simulator's loop and queue.  One list, the
# package's own (conro/__init__.py imports nothing heavy, as pyproject's version read does).
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "src"))
from conro import COMPILABLE  # noqa: E402

MODULES = list(COMPILABLE)

# Written in Cython itself (C memory calls, no pure-Python counterpart: hugepages.py imports
# it where it was built and does without it elsewhere): the object allocator's arenas on
# huge pages (docs/performance.md, section 14).
NATIVE = {"conro.sim._hugepages": "src/conro/sim/_hugepages.pyx"}

# Results must be the same bytes as the pure path's: Python's semantics for division,
# modulo and indexing (Cython's defaults, spelled out), annotations not read as C types
# (a `t: float` would become a C double and turn an int argument into a float), and no
# fused multiply-add (a*b+c rounded once would differ from Python's two roundings).
DIRECTIVES = {
    "language_level": 3,
    "annotation_typing": False,
    "cdivision": False,
    "wraparound": True,
    "boundscheck": True,
    "binding": True,
    "embedsignature": True,
}
CFLAGS = ["-O2", "-ffp-contract=off", "-fno-fast-math"]


def _warn(message: str) -> None:
    print(f"conro: {message}; that module stays pure Python", file=sys.stderr)


class OptionalBuildExt(build_ext):
    """build_ext that leaves out what it cannot build instead of failing the install."""

    def run(self) -> None:
        try:
            super().run()
        except (CCompilerError, CompileError, ExecError, PlatformError) as e:
            _warn(f"cannot build C extensions ({e})")
            self.extensions = []
        if self.inplace:
            self._remove_stale()

    def _remove_stale(self) -> None:
        """Remove the in-place builds of the modules this build left pure: an older build
        of a module left in the source tree would be imported instead of its source."""
        built = {ext.name for ext in self.extensions}
        for name in [*MODULES, *NATIVE]:
            path = self.get_ext_fullpath(name)
            if name not in built and os.path.exists(path):
                os.remove(path)
                print(f"conro: removed {path}, an older build of {name}", file=sys.stderr)

    def build_extensions(self) -> None:
        # One by one; what fails leaves the list, so that nothing later (the copy into the
        # source tree of an editable install, the wheel's file list) looks for it.
        self.check_extensions_list(self.extensions)
        for ext in list(self.extensions):
            try:
                self.build_extension(ext)
            except (CCompilerError, CompileError, ExecError, PlatformError) as e:
                _warn(f"{ext.name} did not compile ({e})")
                self.extensions.remove(ext)


def _extensions() -> list[Extension]:
    if os.environ.get("CONRO_PURE", "") == "1":
        return []
    try:
        from Cython.Build import cythonize
    except ImportError:
        print("conro: Cython is not installed; building pure Python", file=sys.stderr)
        return []
    exts = [
        Extension(
            name,
            ["src/" + name.replace(".", "/") + ".py"],
            extra_compile_args=CFLAGS,
        )
        for name in MODULES
    ]
    exts += [Extension(name, [path], extra_compile_args=CFLAGS) for name, path in NATIVE.items()]
    try:
        return list(
            cythonize(
                exts,
                compiler_directives=DIRECTIVES,
                build_dir="build/cython",
                quiet=True,
            )
        )
    except Exception as e:  # a Cython error: the whole build stays pure Python
        print(f"conro: Cython failed ({e}); building pure Python", file=sys.stderr)
        return []


setup(ext_modules=_extensions(), cmdclass={"build_ext": OptionalBuildExt})
