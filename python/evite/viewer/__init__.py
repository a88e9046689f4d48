"""What a person looks at: the replay page of recorded epochs (docs/replay.md)."""

from evite.viewer.page import PAGE_FORMAT, panel_data, write_page

__all__ = ["PAGE_FORMAT", "panel_data", "write_page"]
