__robot(0, "puma560");
    __robot_set(1, "plane_x", __q(-149.09, "mm"));
    __robot_set(2, "elbow", "auto");
    __robot_set(3, "arm", "left");
    __robot_set(4, "resolution", __q(0.5, "mm"));
    __robot_set(5, "home", __pt(__q(150.0, "mm"), __q(350.0, "mm")));
       __joint_set(6, 1, "min", __q(-160.0, "deg")); __joint_set(7, 1, "max", __q(160.0, "deg")); 
       __dh_set(8, 2, "a", __q(431.8, "mm")); __dh_set(9, 2, "d", __q(149.09, "mm")); __dh_set(10, 2, "alpha", __q(0.0, "deg"));

__card(11, "pcl832");
    __card_set(12, "base", 0x240);
    __card_set(13, "dda", __q(15.0, "ms"));
    __card_set(14, "max_pulses", 4095);
       __axis_set(15, 1, "joint", 1); __axis_set(16, 1, "gear", 62.61); __axis_set(17, 1, "encoder", 1000); __axis_set(18, 1, "gain", 8); __axis_set(19, 1, "invert", true);

let __path = __path_new(20, "circle");
    __path.__from(21, __pt(__q(400.0, "mm"), __q(300.0, "mm")));
    __path.__arc_center(22, __pt(__q(400.0, "mm"), __q(300.0, "mm")), __pt(__q(450.0, "mm"), __q(300.0, "mm")), "ccw");
    __path.__arc_via(23, __pt(__q(500.0, "mm"), __q(300.0, "mm")), __pt(__q(450.0, "mm"), __q(350.0, "mm")));
let circle = __path.__finish(20);
__move(24, circle, "speed", __q(20.0, "mm/s"), true, ());
