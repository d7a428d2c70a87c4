"""Errors about the scene itself (nothing to work on, wrong kind of object)."""

from ..geometry.errors import MessageTemplateError


class SceneInputError(MessageTemplateError):
    """The scene or selection cannot be used; the message says what to change."""
