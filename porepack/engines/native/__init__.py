"""The native rule: the compiled fall-and-roll kernels of disks (`kernel`) and spheres
(`sphere_kernel`), the drivers that feed them a stream (`deposit`, `spheres`) through one
chunk loop (`driver`), the engine wrapper (`engine`) and the recorded paths (`paths`); the
invariants every pack satisfies are measured in `porepack.measure.invariants`."""
