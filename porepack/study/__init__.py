"""Studies over many packs: parameter sweeps (`sweep`) with a resumable store (`store`)
run by executors (`executors`), the quadratic fit (`fit`), the engine comparison
statistics (`compare`), collective settling (`settling`: how far grains move after they
first came to rest), the run-time-against-error benchmarks (`bench`) and the stability
campaign (`stress`)."""
