const __q_89d33d36d86c4ceb = __q(40.0, "mm/s"); const __q_1bd346d86ed58ddd = __q(1.0, "s"); __robot(0, "puma560");
    __robot_set(1, "blend", __q(0.5, "mm"));

__robot_set(2, "blend", __q(1.0, "mm"));
const tol = __q(0.2, "mm");
fn seam_move(p) { __move(3, p, "time_optimal", (), false, global::tol); }
let __path = __path_new(4, "seam");
    __path.__from(5, __pt(__q(400.0, "mm"), __q(300.0, "mm")));
    __path.__line(6, __pt(__q(450.0, "mm"), __q(320.0, "mm")));
    __path.__line(7, __pt(__q(500.0, "mm"), __q(300.0, "mm")));
let seam = __path.__finish(4);
__move(8, seam, "time_optimal", (), false, __q(0.5, "mm"));
__move(9, seam, "cruise", (), false, __q(0.0, "mm"));                  // exact stops for this move
__move(10, seam, "constant_energy",  "max", true, __q(1.0, "mm"));
__move(11, seam, "constant_energy", __q(0.2, "J"), true, __q(1.0, "mm"));
__move(12, seam, "speed", __q(40.0, "mm/s"), true, __q(0.2, "mm"));
__move(13, seam, "speed", __q(40.0, "mm/s"), false, 2 * tol);
__move(14, seam, "speed", |s| __q_89d33d36d86c4ceb, false, __q(1.0, "mm"));
__move(15, seam, "speed", |s| __q_89d33d36d86c4ceb + s / __q_1bd346d86ed58ddd, false, tol * 2);
__move(16, seam, "speed", __q(40.0, "mm/s") * 2, true, __q(1.0, "mm")
);
let blend = __q(30.0, "mm/s");                          // still an ordinary name
__move(17, seam, "speed", blend, false, __q(1.0, "mm"));
__move(18, __segment_path(18, "line", __pt(__q(500.0, "mm"), __q(250.0, "mm"))), "time_optimal", (), false, __q(1.0, "mm"));
