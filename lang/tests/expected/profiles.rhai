const __q_89d33d36d86c4ceb = __q(40.0, "mm/s"); const __q_a7f800eeb932c915 = __q(20.0, "mm/s"); const __q_41ed9437233ef561 = __q(80.0, "mm"); let __path = __path_new(0, "weld");
    __path.__from(1, __pt(__q(150.0, "mm"), __q(350.0, "mm")));
    __path.__line(2, __pt(__q(450.0, "mm"), __q(350.0, "mm")));
let weld = __path.__finish(0);

__move(3, weld, "time_optimal", (), false, ());                     // fastest under every velocity AND acceleration limit (TOPP)
__move(4, weld, "constant_energy", __q(2.0, "J"), false, ());              // kinetic energy ½ q̇ᵀM(q)q̇ held at 2 J
__move(5, weld, "constant_energy",  "max", false, ());              // the largest constant energy the limits allow
__move(6, weld, "speed", __q(40.0, "mm/s"), false, ());                    // constant path speed
__move(7, weld, "speed", |s| __q_89d33d36d86c4ceb + __q_a7f800eeb932c915 * sin(s / __q_41ed9437233ef561), false, ());   // any λ̇ = f(λ), a Rhai closure
__wait(8, __q(500.0, "ms"));
