"""From packs to flow: voxel images of 3D packs, their pore structure and permeability."""
