// A 2D dam-break column for the prep tests: a water column 0.5 m wide and 1 m high in a
// tank 2 m x 1.5 m. The tank walls are no-slip (`wall`), the floor free-slip (`slip`).
h = 0.1;
Point(1) = {0, 0, 0, h};   Point(2) = {0.5, 0, 0, h};
Point(3) = {0.5, 1, 0, h}; Point(4) = {0, 1, 0, h};
Point(5) = {2, 0, 0, h};   Point(6) = {2, 1.5, 0, h}; Point(7) = {0, 1.5, 0, h};
Line(1) = {1, 2}; Line(2) = {2, 3}; Line(3) = {3, 4}; Line(4) = {4, 1};
Line(5) = {2, 5}; Line(6) = {5, 6}; Line(7) = {6, 7}; Line(8) = {7, 4};
Curve Loop(1) = {1, 2, 3, 4};
Plane Surface(1) = {1};
Physical Surface("water") = {1};
Physical Curve("slip") = {1, 5};
Physical Curve("wall") = {4, 8, 6};
