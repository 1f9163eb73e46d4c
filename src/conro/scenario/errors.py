"""One error for every bad scenario: the file, the key path and the reason."""


class ScenarioError(ValueError):
    def __init__(self, where: str, path: str, reason: str) -> None:
        self.where = where
        self.path = path
        self.reason = reason
        super().__init__(f"{where}: {path}: {reason}" if path else f"{where}: {reason}")
