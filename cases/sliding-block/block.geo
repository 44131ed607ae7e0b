// A frictional block on a 35 deg incline. s along the bed (down to the right), n normal to it:
// (x, y) = (s cos(theta) + n sin(theta), -s sin(theta) + n cos(theta)).
// Block: s in [0.2, 0.7] m, n in [0, 0.1] m; bed s in [0, 3] m. Physical groups: surface
// "landslide", curve "basal" (the sliding contact: elements on it use basal_friction_angle).
theta = 35 * Pi / 180;
H = 0.1; h = H / 10;
c = Cos(theta); s = Sin(theta);
Point(1) = {0, 0, 0, h};
Point(2) = {0.2 * c, -0.2 * s, 0, h};
Point(3) = {0.7 * c, -0.7 * s, 0, h};
Point(4) = {3.0 * c, -3.0 * s, 0, h};
Point(5) = {0.7 * c + H * s, -0.7 * s + H * c, 0, h};
Point(6) = {0.2 * c + H * s, -0.2 * s + H * c, 0, h};
Line(1) = {1, 2};
Line(2) = {2, 3};
Line(3) = {3, 4};
Line(4) = {3, 5};
Line(5) = {5, 6};
Line(6) = {6, 2};
Curve Loop(1) = {2, 4, 5, 6};
Plane Surface(1) = {1};
Physical Surface("landslide") = {1};
Physical Curve("basal") = {1, 2, 3};
