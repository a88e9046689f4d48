"""evite: evolution and information theory for autonomous robotic exploration."""

__version__ = "0.1.0"


def _register_env() -> None:
    try:
        from evite.env import register
    except ImportError:  # gymnasium missing: the environment is simply not registered
        return
    register()


_register_env()
