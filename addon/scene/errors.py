"""Errors about the scene itself (nothing to work on, wrong kind of object)."""


class SceneInputError(Exception):
    """The scene or selection cannot be used; the message says what to change."""
