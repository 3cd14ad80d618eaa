card.axis[2].gain = 10;
__goto(0, __pt(__q(400.0, "mm"), __q(300.0, "mm")));
__move(1, __segment_path(1, "line", __pt(__q(500.0, "mm"), __q(300.0, "mm"))), "speed", __q(20.0, "mm/s"), false);
