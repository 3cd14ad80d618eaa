const __q_0bc74fd3b34801fe = __q(300.0, "mm"); const __q_45212056e3bcb545 = __q(0.0, "mm"); const pitch = __q(8.0, "mm");
fn zigzag(n, w) {                           // paths computed by script
    let __path = __path_new(0, "z");
        __path.__from(1, __pt(global::__q_0bc74fd3b34801fe, global::__q_45212056e3bcb545));
        for i in 0..n {
            __path.__line(2, __pt(global::__q_0bc74fd3b34801fe + w, (2*i+1) * global::pitch));
            __path.__line(3, __pt(global::__q_0bc74fd3b34801fe,     (2*i+2) * global::pitch));
        }
    let z = __path.__finish(0);
    z
}
__move(4, zigzag(10, __q(200.0, "mm")), "time_optimal", (), false);
