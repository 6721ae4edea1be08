// A block with a round through hole: OpenCASCADE's boolean difference, for
// the CAD route (quadmesh box_minus_cylinder.geo reads it through Gmsh's
// library). 7 CAD faces (the cylinder's one with its seam), 15 CAD edges.
SetFactory("OpenCASCADE");
Box(1) = {0, 0, 0, 2, 2, 1};
Cylinder(2) = {1, 1, -0.5, 0, 0, 2, 0.5};
BooleanDifference(3) = {Volume{1}; Delete;}{Volume{2}; Delete;};
