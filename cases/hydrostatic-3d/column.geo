// A 1 m water column at rest in a brimful 0.5 m x 0.5 m tank (hydrostatic-3d): the 2D case
// (../hydrostatic-2d) in 3D. Physical groups as DESIGN.md names them: volume "water", the
// tank's floor and four sides "wall" (no-slip). The walls end at the water line, as in 2D
// (../hydrostatic-2d/README.md says why). h: the element size (the case's resolutions set
// mesh.size instead).
SetFactory("OpenCASCADE");
h = 0.0625;
W = 0.5;
H = 1.0;
e = 1e-6;
Box(1) = {0, 0, 0, W, W, H};
MeshSize{ PointsOf{ Volume{1}; } } = h;
Physical Volume("water") = {1};
top() = Surface In BoundingBox{-e, -e, H - e, W + e, W + e, H + e};
sides() = Surface In BoundingBox{-e, -e, -e, W + e, W + e, H + e};
sides() -= top();
Physical Surface("wall") = {sides()};
