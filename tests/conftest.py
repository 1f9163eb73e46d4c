"""The test process renders videos and imports mujoco early (test_physics), so it picks
mujoco's OpenGL backend first, as an application would; a MUJOCO_GL set outside stands."""

from conro.physics.gl import prefer_headless_gl

prefer_headless_gl()
