"""The native rule: the compiled fall-and-roll kernels of disks (`kernel`) and spheres
(`sphere_kernel`), the drivers that feed them a stream (`deposit`, `spheres`) through one
chunk loop (`driver`), the engine wrapper (`engine`), the invariants every pack satisfies
(`invariants`) and the recorded paths (`paths`)."""
