const __q_b1881dbe568fcd94 = __q(1.0, "mm"); // `line`, `gain`, `path`, `move` stay ordinary names outside motion statements.
let line = 3;
line = line + 1;
let gain = line * 2;
let path = [1, 2, 3];
let move = 0;
move += path.len();
let total = __q(0.0, "mm");
for (x, i) in path {
    total += x * __q_b1881dbe568fcd94;
}
let f = |a, b| a + b;
let r = __q(250.0, "mm");
let v = -r + __pt(__q(1.0, "mm"), __q(2.0, "mm")).y;
__home(0);
