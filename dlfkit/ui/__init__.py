"""The workbench's user interface: bokeh figures (:mod:`.plotting`) and ipywidgets panels
(:mod:`.panels`). Imported on demand (bokeh and ipywidgets are the ``notebooks`` extra)."""

__all__: list[str] = []   # the submodules are imported on demand
