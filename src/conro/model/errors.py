"""The one error type of the model layer.

It lives in its own leaf module so that every model file (connectors, links,
configuration, shapes) can raise it without import cycles.
"""


class ConfigurationError(ValueError):
    """A configuration (or part of one) breaks a rule; the message names the item.

    A ValueError so that callers who only know "bad value" still catch it.
    """
