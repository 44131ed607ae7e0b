// A 3D water column 0.4 x 0.3 x 0.6 m on a floor (`slip`) beside a wall (`wall`).
h = 0.1;
Point(1) = {0, 0, 0, h}; Point(2) = {0.4, 0, 0, h}; Point(3) = {0.4, 0.3, 0, h}; Point(4) = {0, 0.3, 0, h};
Line(1) = {1, 2}; Line(2) = {2, 3}; Line(3) = {3, 4}; Line(4) = {4, 1};
Curve Loop(1) = {1, 2, 3, 4};
Plane Surface(1) = {1};
out[] = Extrude {0, 0, 0.6} { Surface{1}; };
Physical Volume("water") = {out[1]};
Physical Surface("slip") = {1};
Physical Surface("wall") = {out[5]};
