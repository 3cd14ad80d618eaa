__axis_set(0, 2, "gain", 10);
__goto(1, __pt(__q(400.0, "mm"), __q(300.0, "mm")));
__move(2, __segment_path(2, "line", __pt(__q(500.0, "mm"), __q(300.0, "mm"))), "speed", __q(20.0, "mm/s"), false, ());
