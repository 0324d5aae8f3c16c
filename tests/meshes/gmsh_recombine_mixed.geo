// A triangle with 3 segments per side, meshed with Mesh.RecombineAll = 1 alone: Gmsh's
// Blossom recombination leaves 3 triangles beside 3 quads (Gmsh 4.15). With
// Mesh.SubdivisionAlgorithm = 1 as well, the same surface gives 21 quads.
// Regenerate: gmsh -2 -format msh41 gmsh_recombine_mixed.geo
Mesh.RecombineAll = 1;
Point(1) = {0, 0, 0};
Point(2) = {1, 0, 0};
Point(3) = {0.3, 0.8, 0};
Line(1) = {1, 2};
Line(2) = {2, 3};
Line(3) = {3, 1};
Curve Loop(1) = {1, 2, 3};
Plane Surface(1) = {1};
Transfinite Curve{1, 2, 3} = 4;
Physical Curve("edge", 1) = {1, 2, 3};
Physical Surface("gap", 1) = {1};
