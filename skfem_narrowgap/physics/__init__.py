"""Gas and gap physics: plain functions of scalars and arrays, no meshes."""
