"""The finite elements: meshes, forms, the gap (GapFE), plates, rigid panels on a gap."""
