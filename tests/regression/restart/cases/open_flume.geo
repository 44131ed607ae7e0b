// The tiny dam break with no wall at the far end and a short floor: the water runs off the
// floor's end and falls out of the domain (the rigid nodes' box plus a margin).
a = 0.1;
L = 2 * a;
H = 3 * a;
h = a / 4;
Point(1) = {0, 0, 0, h};
Point(2) = {a, 0, 0, h};
Point(3) = {a, 2 * a, 0, h};
Point(4) = {0, 2 * a, 0, h};
Point(5) = {L, 0, 0, h};
Point(7) = {0, H, 0, h};
Line(1) = {1, 2};
Line(2) = {2, 3};
Line(3) = {3, 4};
Line(4) = {4, 1};
Line(5) = {2, 5};
Line(7) = {7, 4};
Curve Loop(1) = {1, 2, 3, 4};
Plane Surface(1) = {1};
Physical Surface("water") = {1};
Physical Curve("wall") = {1, 4, 5, 7};
