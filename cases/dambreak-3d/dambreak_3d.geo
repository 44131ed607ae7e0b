// 3D dam break of Martin & Moyce (1952), n^2 = 2: the 2D case (../dambreak-2d) extruded
// across a tank D = a wide: a water column a = 2.25 in (0.05715 m) long, D wide and 2a high
// at the left end of a dry tank 8a long and 3a high, open at the top. Physical groups as
// DESIGN.md names them: volume "water"; surfaces "wall" (floor, left and far walls, no-slip
// as in 2D) and "slip" (the two side walls y = 0 and y = D, free-slip: the flow does not
// feel them, so it is the 2D one). h: the element size, 10 across the column (the case's
// resolutions set mesh.size instead).
SetFactory("OpenCASCADE");
a = 0.05715;
L = 8 * a;
D = a;
H = 3 * a;
h = a / 10;
e = 1e-6;
Box(1) = {0, 0, 0, a, D, 2 * a};   // the water column
Box(2) = {0, 0, 0, L, D, H};       // the tank
pieces() = BooleanFragments{ Volume{1}; Delete; }{ Volume{2}; Delete; };
// Keep the tank's walls, not the air: only the water is meshed in 3D.
air() = Volume In BoundingBox{-e, -e, -e, L + e, D + e, H + e};
air() -= {1};
Delete { Volume{air()}; }
MeshSize{ PointsOf{ Volume{1}; } } = h;
MeshSize{ PointsOf{ Surface{:}; } } = h;
Physical Volume("water") = {1};
floor() = Surface In BoundingBox{-e, -e, -e, L + e, D + e, e};
left() = Surface In BoundingBox{-e, -e, -e, e, D + e, H + e};
far() = Surface In BoundingBox{L - e, -e, -e, L + e, D + e, H + e};
side0() = Surface In BoundingBox{-e, -e, -e, L + e, e, H + e};
side1() = Surface In BoundingBox{-e, D - e, -e, L + e, D + e, H + e};
Physical Surface("wall") = {floor(), left(), far()};
Physical Surface("slip") = {side0(), side1()};
