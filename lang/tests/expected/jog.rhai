// The REPL's jogging and setting forms, usable in files too.
__axis_set(0, 2, "gain", 10);
__card_set(1, "dda", __q(10.0, "ms"));
__joint_set(2, 2, "vmax", __q(30.0, "deg/s"));
__robot_set(3, "elbow", "up");
__goto(4, __pt(__q(400.0, "mm"), __q(300.0, "mm")));
__goto_by(5, __pt(__q(0.0, "deg"), __q(5.0, "deg"), __q(0.0, "deg")));
__goto_by(6, __pt(__q(10.0, "mm"), __q(0.0, "mm")));
__move(7, __segment_path(7, "line_by", __pt(__q(10.0, "mm"), __q(0.0, "mm"))), "speed", __q(5.0, "mm/s"), false, ());
let __path = __path_new(8, "step");
    __path.__from(9, here);
    __path.__line_by(10, __pt(__q(0.0, "mm"), __q(20.0, "mm")));
    __path.__line(11, here);
let step = __path.__finish(8);
let by = joints;
__goto(12, by);
