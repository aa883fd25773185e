"""Every figure porepack draws: packs (`pack`), study figures (`study`), the engine
cross-check (`compare`) and its campaigns (`campaign`), benchmark plots (`bench`), the
notebook view of a pack (`notebook`).
matplotlib is imported only when a figure is drawn."""
