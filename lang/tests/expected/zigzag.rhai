const pitch = __q(8.0, "mm");
fn zigzag(n, w) {                           // paths computed by script
    let __path = __path_new(0, "z");
        __path.__from(1, __pt(__q(300.0, "mm"), __q(0.0, "mm")));
        for i in 0..n {
            __path.__line(2, __pt(__q(300.0, "mm") + w, (2*i+1) * global::pitch));
            __path.__line(3, __pt(__q(300.0, "mm"),     (2*i+2) * global::pitch));
        }
    let z = __path.__finish(0);
    z
}
__move(4, zigzag(10, __q(200.0, "mm")), "time_optimal", (), false, ());
