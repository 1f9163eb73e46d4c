"""What can go wrong in the physics host (importable without loading MuJoCo)."""


class PhysicsError(RuntimeError):
    """The physics went wrong (a NaN): the run cannot be trusted."""


class RenderError(RuntimeError):
    """Offscreen rendering cannot start on this machine."""


__all__ = ["PhysicsError", "RenderError"]
