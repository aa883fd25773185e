"""The native rule: the compiled fall-and-roll kernels of disks (`disk_kernel`) and spheres
(`sphere_kernel`), run by one driver (`driver`) through the per-dimension spec
(`dimensions`) with the codes both kernels return (`codes`); the public entry
(`deposition`: `simulate`, `deposit_stream`, the sequences and their `trace_*` twins), the
engine wrapper (`engine`) and the kernels' path rows read into `porepack.paths`
(`path_rows`); the invariants every pack satisfies are measured in
`porepack.measure.invariants`."""
