"""evite: evolution and information theory for autonomous robotic exploration."""

__version__ = "0.1.0"
