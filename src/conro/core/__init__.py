"""The CONRO module controller: sans-IO and MicroPython-clean.

Nothing in this package imports from outside it (no simulator, physics, OS, typing,
dataclasses or enum at run time), so the same files run on CPython and on MicroPython.
"""
