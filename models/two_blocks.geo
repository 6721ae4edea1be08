// Two blocks glued along a common face: the shared face's curves carry three
// surfaces each (a non-manifold model, as multi-volume CAD gives).
// Regenerate: gmsh -2 -format msh41 -o two_blocks.msh two_blocks.geo
SetFactory("OpenCASCADE");
Box(1) = {0, 0, 0, 1, 1, 1};
Box(2) = {1, 0.2, 0.2, 1.2, 0.6, 0.6};
BooleanFragments{ Volume{1}; Delete; }{ Volume{2}; Delete; }
Mesh.MeshSizeMin = 0.06;
Mesh.MeshSizeMax = 0.12;
Mesh.Algorithm = 6;
