"""The colours every picture, the report and its replay share (no drawing library here)."""

GAIT_COLOURS = {
    "hold": "#8c8c8c",
    "caterpillar": "#1f77b4",
    "rolling": "#17becf",
    "butterfly": "#ff7f0e",
    "four-legged-walk": "#2ca02c",
    "six-legged-walk": "#9467bd",
    "legged-walk": "#8c564b",
}
NO_AGREEMENT = "#d9d9d9"  # a component that has not agreed (gait null)

# The default behaviours; a left and a right one are a dark and a light shade of one hue.
BEHAVIOUR_COLOURS = {
    "hold": "#8c8c8c",
    "caterpillar": "#1f77b4",
    "roll": "#17becf",
    "stroke-left": "#e6550d",
    "stroke-right": "#fdae6b",
    "stem": "#c49c94",
    "step-left": "#31a354",
    "step-right": "#a1d99b",
    "spine-sway": "#756bb1",
}
NO_BEHAVIOUR = "#ffffff"  # negotiating, or no rule matched: the joints hold where they are
FAILED = "#404040"
# the pieces of a robot, in the order the video colours them (physics/video.py)
PIECES = ("#3373e6", "#f28c26", "#4dbf59", "#d94d59")
_MORE = ("#e377c2", "#bcbd22", "#7f7f7f", "#aec7e8", "#ff9896", "#c5b0d5", "#dbdb8d")


def behaviour_colour(name: str | None) -> str:
    """The colour of a behaviour (a user's own ones get a fixed colour from their name)."""
    if name is None:
        return NO_BEHAVIOUR
    if name in BEHAVIOUR_COLOURS:
        return BEHAVIOUR_COLOURS[name]
    return _MORE[sum(name.encode()) % len(_MORE)]


def gait_colour(name: str | None) -> str:
    if name is None:
        return NO_AGREEMENT
    return GAIT_COLOURS.get(name) or _MORE[sum(name.encode()) % len(_MORE)]


def dark(colour: str) -> bool:
    """True if black text would be hard to read on this colour."""
    r, g, b = (int(colour[k : k + 2], 16) for k in (1, 3, 5))
    return 0.299 * r + 0.587 * g + 0.114 * b < 140
