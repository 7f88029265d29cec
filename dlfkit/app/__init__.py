"""Applications on top of the engine: the command line (:mod:`.cli`), the report (:mod:`.report`,
with its offline page template in ``templates/``) and the benchmark (:mod:`.bench`)."""

__all__: list[str] = []   # the submodules are imported on demand
