// A machined bracket: a plate with a boss, a through hole and a slot.
// Regenerate: gmsh -2 -format msh41 -o bracket.msh bracket.geo
SetFactory("OpenCASCADE");
Box(1) = {0, 0, 0, 60, 40, 8};
Cylinder(2) = {45, 20, 8, 0, 0, 12, 11};
BooleanUnion(3) = { Volume{1}; Delete; }{ Volume{2}; Delete; };
Cylinder(4) = {45, 20, -1, 0, 0, 22, 6};
Box(5) = {8, 14, -1, 20, 12, 10};
BooleanDifference(6) = { Volume{3}; Delete; }{ Volume{4}; Volume{5}; Delete; };
Mesh.MeshSizeMin = 1.5;
Mesh.MeshSizeMax = 3;
Mesh.Algorithm = 6;
