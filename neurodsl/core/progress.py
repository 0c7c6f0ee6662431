"""Progress as a value: one display of named bars, handed to what runs long (a closed-loop run, a
tuning run, an experiment, a study) instead of each drawing its own (diffrax's
``progress_meter=…``).

``Progress(columns, transient=…, enabled=…)`` is a context manager (or ``init()`` … ``close()``);
``task(name, total, …)`` adds a bar, ``step(name, completed=…, …)`` moves it, ``reset`` starts it
over.  Disabled (``enabled=False``, or :data:`NO_PROGRESS`) every call does nothing, so callers do
not branch.  The display is rich's (loaded only when one is shown); :data:`COLUMNS` names what a
bar may show.
"""

from __future__ import annotations

from typing import Any

__all__ = ["Progress", "NO_PROGRESS", "COLUMNS"]

#: what a bar may show, in the order given: its label, done/total, the bar, a free text field
#: ``info``, a time field ``t`` (s), the time elapsed, the time remaining
COLUMNS = ("description", "count", "bar", "info", "time", "elapsed", "remaining")


def _column(name: str):
    from rich import progress as rp

    if name == "description":
        return rp.TextColumn("[bold]{task.description}")
    if name == "count":
        return rp.MofNCompleteColumn()
    if name == "bar":
        return rp.BarColumn()
    if name == "info":
        return rp.TextColumn("{task.fields[info]}")
    if name == "time":
        return rp.TextColumn("{task.fields[t]:.1f} s")
    if name == "elapsed":
        return rp.TimeElapsedColumn()
    if name == "remaining":
        return rp.TimeRemainingColumn()
    raise ValueError(f"unknown progress column '{name}' (columns: {', '.join(COLUMNS)})")


class Progress:
    """A display of named progress bars (see the module doc)."""

    def __init__(
        self,
        columns: tuple[str, ...] = ("description", "count", "bar", "elapsed"),
        *,
        transient: bool = False,
        enabled: bool = True,
        console: Any = None,
    ):
        unknown = [c for c in columns if c not in COLUMNS]
        if unknown:
            raise ValueError(f"unknown progress column '{unknown[0]}' (columns: {', '.join(COLUMNS)})")
        self.columns, self.transient, self.enabled, self.console = tuple(columns), transient, enabled, console
        self._bar = None
        self._ids: dict[str, Any] = {}

    def init(self) -> "Progress":
        """Show the display (a no-op when disabled or shown already)."""
        if self.enabled and self._bar is None:
            from rich.progress import Progress as RichProgress

            kw = {"console": self.console} if self.console is not None else {}
            self._bar = RichProgress(*(_column(c) for c in self.columns), transient=self.transient, **kw)
            self._bar.start()
        return self

    def task(self, name: str, total: float | None = None, completed: float = 0, **fields) -> None:
        """A bar ``name`` (its label: ``description=…``, else the name) with its fields."""
        if self._bar is not None:
            label = fields.pop("description", name)
            self._ids[name] = self._bar.add_task(label, total=total, completed=completed, **fields)

    def step(self, name: str, completed: float | None = None, **kw) -> None:
        """Move bar ``name`` to ``completed`` (and set ``total``, ``description`` or fields)."""
        if self._bar is not None:
            self._bar.update(self._ids[name], completed=completed, **kw)

    def reset(self, name: str, total: float | None = None, completed: float = 0) -> None:
        if self._bar is not None:
            self._bar.reset(self._ids[name], total=total, completed=completed)

    def close(self) -> None:
        if self._bar is not None:
            self._bar.stop()
            self._bar = None

    def __enter__(self) -> "Progress":
        return self.init()

    def __exit__(self, *exc) -> None:
        self.close()


#: a display that shows nothing
NO_PROGRESS = Progress(enabled=False)
