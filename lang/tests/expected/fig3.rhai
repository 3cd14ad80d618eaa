// examples/fig3.pmo: the paper's experiment, Fig. 3 path, time-optimal cruise.
__robot(0, "puma560");
    __robot_set(1, "plane_x", __q(-149.09, "mm"));          // joint 1 fixed at 90°: the arm moves in the plane x = -d2
    __robot_set(2, "elbow", "up");                      // up | down | auto (auto = keep continuity, respect limits)
       __joint_set(3, 2, "vmax", __q(0.5, "rad/s")); __joint_set(4, 2, "amax", __q(1.0, "rad/s^2")); 
       __joint_set(5, 3, "vmax", __q(0.5, "rad/s")); __joint_set(6, 3, "amax", __q(1.0, "rad/s^2"));


__card(7, "pcl832");
    __card_set(8, "dda", __q(15.0, "ms"));                     // the card can only do multiples of its tick: report the real one
       __axis_set(9, 2, "joint", 2); __axis_set(10, 2, "gear", 107.36); __axis_set(11, 2, "encoder", 800);  __axis_set(12, 2, "gain", 8); 
       __axis_set(13, 3, "joint", 3); __axis_set(14, 3, "gear", 53.69);  __axis_set(15, 3, "encoder", 1000); __axis_set(16, 3, "gain", 8);


let __path = __path_new(17, "weld");                        // wrist-centre coordinates (y, z) in the plane, mm
    __path.__from(18, __pt(__q(150.0, "mm"), __q(350.0, "mm")));
    __path.__line(19, __pt(__q(450.0, "mm"), __q(350.0, "mm")));                          // horizontal line
    __path.__arc_radius(20, __pt(__q(666.506, "mm"), __q(225.0, "mm")), __q(250.0, "mm"), "cw");     // big radius arc
    __path.__line(21, __pt(__q(766.506, "mm"), __q(51.795, "mm")));                   // sloping line
    __path.__arc_radius(22, __pt(__q(723.205, "mm"), __q(-23.205, "mm")), __q(50.0, "mm"), "cw");  // small radius arc
let weld = __path.__finish(17);

__goto(23, weld.start);                   // joint-space move to the start, synchronised trapezoid
__move(24, weld, "cruise", (), false, ());                  // the paper's method: dominant joint at its limit, trapezoid transients
