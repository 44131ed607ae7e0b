SetFactory("OpenCASCADE");
Box(1) = {0, 0, 0, 0.4, 0.4, 0.6};
MeshSize{ PointsOf{ Volume{1}; } } = 0.1;
Physical Volume("water") = {1};
Physical Surface("slip") = {1, 2, 3, 4};
Physical Surface("terrain") = {5};
