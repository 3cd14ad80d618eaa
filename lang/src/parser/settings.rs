//! The settings table of `robot` and `card` blocks. Data, not code: a new
//! setting (e.g. a simulator parameter) is one line here.

/// What follows a setting's name.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ValueShape {
    /// `dda 15 ms;`: any expression.
    Expr,
    /// `elbow up;`: one of these words.
    Word(&'static [&'static str]),
    /// `invert;`: nothing (passed as `true`).
    Flag,
    /// `plane x = E;`: one of these axis words, `=`, an expression; the key
    /// becomes `plane_x`.
    AxisAssign(&'static [&'static str]),
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SettingSpec {
    pub name: &'static str,
    pub shape: ValueShape,
    /// An example, for "needs a value" help.
    pub example: &'static str,
}

/// `joint N { … }`, `dh N { … }`, `axis N { … }`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct GroupSpec {
    pub name: &'static str,
    /// The generated function: `__joint_set(ID, N, "vmax", E)`.
    pub call: &'static str,
    pub settings: &'static [SettingSpec],
}

/// `robot NAME { … }` or `card NAME { … }`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct BlockSpec {
    pub keyword: &'static str,
    /// `__robot(ID, "NAME")`
    pub open_call: &'static str,
    /// `__robot_set(ID, "key", E)`
    pub set_call: &'static str,
    pub settings: &'static [SettingSpec],
    pub groups: &'static [GroupSpec],
}

const fn expr(name: &'static str, example: &'static str) -> SettingSpec {
    SettingSpec {
        name,
        shape: ValueShape::Expr,
        example,
    }
}

pub const ROBOT: BlockSpec = BlockSpec {
    keyword: "robot",
    open_call: "__robot",
    set_call: "__robot_set",
    settings: &[
        SettingSpec {
            name: "plane",
            // Only the plane x = −d2 (joint 1 fixed at 90°) is a planar workspace.
            shape: ValueShape::AxisAssign(&["x"]),
            example: "plane x = -149.09 mm;",
        },
        SettingSpec {
            name: "elbow",
            shape: ValueShape::Word(&["up", "down", "auto"]),
            example: "elbow up;",
        },
        SettingSpec {
            name: "arm",
            shape: ValueShape::Word(&["left", "right", "auto"]),
            example: "arm left;",
        },
        expr("resolution", "resolution 0.5 mm;"),
        // The default corner-blending tolerance of every move (0: exact stops).
        expr("blend", "blend 0.5 mm;"),
        expr("home", "home (150 mm, 350 mm);"),
    ],
    groups: &[
        GroupSpec {
            name: "joint",
            call: "__joint_set",
            settings: &[
                expr("vmax", "vmax 0.5 rad/s;"),
                expr("amax", "amax 1 rad/s^2;"),
                expr("min", "min -160 deg;"),
                expr("max", "max 160 deg;"),
            ],
        },
        GroupSpec {
            name: "dh",
            call: "__dh_set",
            settings: &[
                expr("a", "a 431.8 mm;"),
                expr("d", "d 149.09 mm;"),
                expr("alpha", "alpha -90 deg;"),
            ],
        },
    ],
};

pub const CARD: BlockSpec = BlockSpec {
    keyword: "card",
    open_call: "__card",
    set_call: "__card_set",
    settings: &[
        expr("dda", "dda 15 ms;"),
        expr("base", "base 0x240;"),
        expr("max_pulses", "max_pulses 4095;"),
        // The simulator's card-level parameters (runtime/src/sim/params.rs).
        expr("substep_hz", "substep_hz 10000;"),
        expr("dynamics_every", "dynamics_every 20;"),
        expr("friction_smoothing", "friction_smoothing 0.001;"),
        expr("gain_divisor", "gain_divisor 8;"),
        expr("offset_codes", "offset_codes 0;"),
        expr("dac_full_scale_v", "dac_full_scale_v 10;"),
        expr("dac_bits", "dac_bits 12;"),
        expr("fv_full_scale_hz", "fv_full_scale_hz 100000;"),
        expr("fv_filter_s", "fv_filter_s 0.5 ms;"),
    ],
    groups: &[GroupSpec {
        name: "axis",
        call: "__axis_set",
        settings: &[
            expr("joint", "joint 2;"),
            expr("gear", "gear 107.36;"),
            expr("encoder", "encoder 800;"),
            expr("gain", "gain 8;"),
            // The simulator's amplifier and motor on this axis.
            expr("velocity_gain", "velocity_gain 30;"),
            expr("velocity_integral_s", "velocity_integral_s 20 ms;"),
            expr("peak_current", "peak_current 12;"),
            expr("bus_voltage", "bus_voltage 48;"),
            expr("torque_constant", "torque_constant 0.22;"),
            expr("armature_resistance", "armature_resistance 1.6;"),
            expr("armature_inductance", "armature_inductance 0.004;"),
            SettingSpec {
                name: "invert",
                shape: ValueShape::Flag,
                example: "invert;",
            },
        ],
    }],
};

pub const BLOCKS: &[BlockSpec] = &[ROBOT, CARD];

impl BlockSpec {
    pub fn setting(&self, name: &str) -> Option<&'static SettingSpec> {
        self.settings.iter().find(|s| s.name == name)
    }

    pub fn group(&self, name: &str) -> Option<&'static GroupSpec> {
        self.groups.iter().find(|g| g.name == name)
    }

    /// Every word that may start a statement in this block.
    pub fn words(&self) -> Vec<&'static str> {
        self.settings
            .iter()
            .map(|s| s.name)
            .chain(self.groups.iter().map(|g| g.name))
            .collect()
    }

    /// A group whose settings include `name` (for "`vmax` is set per joint").
    pub fn group_having(&self, name: &str) -> Option<&'static GroupSpec> {
        self.groups
            .iter()
            .find(|g| g.settings.iter().any(|s| s.name == name))
    }
}

impl GroupSpec {
    pub fn setting(&self, name: &str) -> Option<&'static SettingSpec> {
        self.settings.iter().find(|s| s.name == name)
    }
}
