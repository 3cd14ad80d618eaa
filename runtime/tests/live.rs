//! The live session: statements executed as they come, on a card that stays.

mod common;

use pmo_runtime::exec::{Outcome, StopLevel};
use pmo_runtime::live::{Live, LiveOptions, Reply, ReplyStatus};

/// The paper's robot and card, and a two-segment path.
fn setup() -> String {
    format!(
        "{}{}",
        common::PAPER_SETUP,
        r#"
path weld {
    from (150 mm, 350 mm);
    line to (450 mm, 350 mm);
    arc  to (666.506 mm, 225 mm) radius 250 mm cw;
}
"#
    )
}

/// Fails with the reply's headline and diagnostics unless it is `ok`.
fn assert_ok(r: &Reply) {
    assert_eq!(
        r.status,
        ReplyStatus::Ok,
        "{}: {:?}",
        r.headline,
        r.diagnostics
    );
}

fn live() -> Live {
    let mut live = Live::new(LiveOptions::default());
    let r = live.submit(&setup());
    assert_ok(&r);
    live
}

#[test]
fn each_statement_moves_at_once_and_the_next_starts_where_the_arm_stopped() {
    let mut live = live();
    let r = live.submit("goto weld.start;");
    assert_eq!(r.status, ReplyStatus::Ok, "{}", r.headline);
    let goto = r.motion.expect("a motion");
    assert!(goto.cycles > 0 && goto.outcome == Outcome::Completed);
    assert!(r.headline.starts_with("ok goto"), "{}", r.headline);
    let r = live.submit("move weld time_optimal;");
    assert_eq!(r.status, ReplyStatus::Ok, "{}", r.headline);
    let program = live.program().unwrap();
    assert_eq!(program.moves.len(), 2);
    // The card kept its state: the second run did not start from a reset arm.
    let status = live.status();
    let card = status.card.expect("opened");
    assert!(card.configured);
    let arm = card.joint_angles.unwrap();
    for j in 1..3 {
        assert!(
            (arm[j] - status.joints[j]).abs() < 2e-3,
            "{arm:?} {:?}",
            status.joints
        );
    }
}

#[test]
fn a_gain_change_between_moves_reaches_the_card_and_changes_the_following_error() {
    let mut live = live();
    live.submit("goto weld.start;");
    let low = live.submit("move weld time_optimal;").motion.unwrap();
    live.submit("goto weld.start;");
    let r = live.submit("card pcl832 { axis 2 { gain 16; } axis 3 { gain 16; } }");
    assert_ok(&r);
    let high = live.submit("move weld time_optimal;").motion.unwrap();
    let program = live.program().unwrap();
    assert_eq!(program.changes.len(), 2, "{:?}", program.changes);
    // A P loop's following error at a given speed is inversely proportional to its gain.
    let ratio = f64::from(low.max_following_error) / f64::from(high.max_following_error);
    assert!(
        (1.6..2.4).contains(&ratio),
        "{} → {}",
        low.max_following_error,
        high.max_following_error
    );
}

#[test]
fn a_fixed_setting_cannot_change_after_motion() {
    let mut live = live();
    live.submit("goto weld.start;");
    let r = live.submit("card pcl832 { axis 2 { gear 50; } }");
    assert_eq!(r.status, ReplyStatus::Error);
    assert!(r.headline.starts_with("error[E0920]"), "{}", r.headline);
}

/// The simulator with a stop button pressed (hold) as it ends the cycle a
/// countdown reaches: a press at a known point of a move. A thread watching
/// the progress instead raced the simulator, which can finish a move before
/// that thread is scheduled (it failed 1 run in 3 on a loaded machine).
struct PressAfter {
    inner: pmo_runtime::sim::SimCard,
    countdown: std::sync::Arc<std::sync::atomic::AtomicI64>,
    stop: pmo_runtime::exec::StopRequest,
}

impl pmo_runtime::card::Card for PressAfter {
    fn reset(&mut self) -> Result<(), pmo_runtime::card::CardError> {
        self.inner.reset()
    }
    fn set_gain(&mut self, axis: u8, gain: u8) -> Result<(), pmo_runtime::card::CardError> {
        self.inner.set_gain(axis, gain)
    }
    fn set_dda_time(&mut self, divisor: u16) -> Result<(), pmo_runtime::card::CardError> {
        self.inner.set_dda_time(divisor)
    }
    fn period_s(&self) -> f64 {
        self.inner.period_s()
    }
    fn load_pulses(&mut self, axis: u8, pulses: i32) -> Result<(), pmo_runtime::card::CardError> {
        self.inner.load_pulses(axis, pulses)
    }
    fn enable_dda(&mut self) -> Result<(), pmo_runtime::card::CardError> {
        self.inner.enable_dda()
    }
    fn read_error_counter(&mut self, axis: u8) -> Result<i32, pmo_runtime::card::CardError> {
        self.inner.read_error_counter(axis)
    }
    fn axis_status(
        &mut self,
        axis: u8,
    ) -> Result<pmo_runtime::card::AxisStatus, pmo_runtime::card::CardError> {
        self.inner.axis_status(axis)
    }
    fn wait_cycle(&mut self) -> Result<u64, pmo_runtime::card::CardError> {
        use std::sync::atomic::Ordering;
        let cycle = self.inner.wait_cycle()?;
        if self.countdown.load(Ordering::Relaxed) > 0
            && self.countdown.fetch_sub(1, Ordering::Relaxed) == 1
        {
            self.stop.request(StopLevel::Hold);
        }
        Ok(cycle)
    }
    fn joint_angles(&self) -> Option<[f64; 3]> {
        self.inner.joint_angles()
    }
    fn is_simulated(&self) -> bool {
        self.inner.is_simulated()
    }
}

#[test]
fn a_stop_press_holds_the_move_and_the_session_goes_on_from_there() {
    use std::sync::{Arc, Mutex, atomic::AtomicI64, atomic::Ordering};
    let countdown = Arc::new(AtomicI64::new(0));
    let stop: Arc<Mutex<Option<pmo_runtime::exec::StopRequest>>> = Arc::default();
    let (c, s) = (countdown.clone(), stop.clone());
    let mut live = Live::with_card(
        LiveOptions::default(),
        Box::new(move |program, params, _| {
            let card = PressAfter {
                inner: pmo_runtime::sim::SimCard::for_program(program, params.clone()),
                countdown: c.clone(),
                stop: s
                    .lock()
                    .unwrap()
                    .clone()
                    .expect("the live session's stop button"),
            };
            Ok(Box::new(pmo_runtime::exec::Executor::new(card))
                as Box<dyn pmo_runtime::live::LiveCard>)
        }),
    );
    *stop.lock().unwrap() = Some(live.stop_request());
    assert_ok(&live.submit(&setup()));
    assert_ok(&live.submit("goto weld.start;"));
    // Press a third of the way into the move (215 cycles).
    countdown.store(70, Ordering::Relaxed);
    let r = live.submit("move weld time_optimal;");
    let m = r.motion.expect("a motion");
    assert_eq!(m.outcome, Outcome::Held, "{}", r.headline);
    let hold = m.hold.unwrap();
    assert!(hold.excess == 0.0, "{hold:?}");
    assert!(hold.cycles > 5, "{hold:?}");
    // The compiler stands where the hold ended, and the pulses sum to it.
    let program = live.program().unwrap();
    assert!(program.moves.last().unwrap().cut_short);
    let status = live.status();
    assert_eq!(status.joints, hold.end_q.unwrap());
    // And goes on from there.
    let r = live.submit("goto weld.start;");
    assert_eq!(r.status, ReplyStatus::Ok, "{}", r.headline);
}

/// A card that records how it is asked to run, then runs the simulator at
/// full speed (the real-time loop itself is `exec_realtime`'s business).
struct Recording {
    inner: pmo_runtime::exec::Executor<pmo_runtime::sim::SimCard>,
    seen: std::sync::Arc<std::sync::Mutex<Vec<pmo_runtime::exec::ExecOptions>>>,
}

impl pmo_runtime::live::LiveCard for Recording {
    fn run(
        &mut self,
        program: &pmo_stdlib::program::PulseProgram,
        range: std::ops::Range<u64>,
        options: &pmo_runtime::exec::ExecOptions,
    ) -> Result<pmo_runtime::exec::ExecutionReport, pmo_runtime::exec::ExecError> {
        self.seen.lock().unwrap().push(options.clone());
        let fast = pmo_runtime::exec::ExecOptions {
            pacing: pmo_runtime::exec::Pacing::Fast,
            ..options.clone()
        };
        self.inner.run(program, range, &fast)
    }

    fn make_safe(&mut self) -> bool {
        self.inner.make_safe()
    }

    fn status(&mut self, axes: &[u8]) -> pmo_runtime::live::CardStatus {
        pmo_runtime::live::LiveCard::status(&mut self.inner, axes)
    }
}

#[test]
fn the_real_cards_loop_settings_reach_every_statements_run() {
    use pmo_runtime::exec::{Pacing, RealtimeOptions};
    use pmo_runtime::live::{LiveTarget, RealCard};
    let realtime = RealtimeOptions {
        priority: Some(42),
        cpu: Some(0),
        lock_memory: false,
    };
    let options = LiveOptions {
        target: LiveTarget::Pcl832(RealCard {
            realtime: realtime.clone(),
            clock_tolerance_ppm: 250.0,
            ..RealCard::default()
        }),
        ..LiveOptions::default()
    };
    let seen = std::sync::Arc::new(std::sync::Mutex::new(Vec::new()));
    let record = seen.clone();
    let mut live = Live::with_card(
        options,
        Box::new(move |program, params, _| {
            let card = pmo_runtime::sim::SimCard::for_program(program, params.clone());
            Ok(Box::new(Recording {
                inner: pmo_runtime::exec::Executor::new(card),
                seen: record.clone(),
            }) as Box<dyn pmo_runtime::live::LiveCard>)
        }),
    );
    assert_ok(&live.submit(&setup()));
    assert_ok(&live.submit("goto weld.start;"));
    assert_ok(&live.submit("move weld time_optimal;"));
    let seen = seen.lock().unwrap();
    assert_eq!(seen.len(), 2);
    for o in seen.iter() {
        assert_eq!(o.pacing, Pacing::RealTime);
        assert_eq!(o.realtime, realtime);
        assert_eq!(o.clock_tolerance_ppm, 250.0);
    }
}
