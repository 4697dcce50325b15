//! Where each foot is meant to be at any moment of a planned walk: stance (rolling heel,
//! flat, ball, toe) and swing (the ankle's path, the ankle's and the toes' angles, the
//! clearance), and which stance leg carries the body.

use super::geometry::{ankle_range, smooth};
use super::plan::*;
use glam::DVec3;
use skel_model::{Figure, JointId};

impl Plan {
    /// The leg's stance at `t`, if it is in one: (time of heel strike, displacement, whether
    /// it ends in a lift, whether it is the first).
    pub(super) fn stance(&self, leg: usize, t: f64) -> Result<Stance, Swing> {
        let swings = &self.swings[leg];
        // A leg's swings follow one another (each lands before the next lifts): the last
        // one lifted by `t` is in the air, or the leg stands where it landed.
        let lifted = swings.partition_point(|s| s.lift <= t);
        let Some(s) = lifted.checked_sub(1).map(|i| swings[i]) else {
            return Ok(Stance {
                strike: self.first_strike[leg],
                at: 0.0,
                lifts: !swings.is_empty(),
                flat: true,
                step: 0,
            });
        };
        if t < s.land {
            return Err(s);
        }
        Ok(Stance {
            strike: s.land,
            at: s.to,
            lifts: lifted < swings.len(),
            flat: s.closing,
            step: s.step,
        })
    }

    /// A foot's pose in stance, `psi` cycles after its heel strike.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn stance_foot(
        &self,
        leg: usize,
        psi: f64,
        at: f64,
        step: usize,
        lifts: bool,
        first: bool,
    ) -> FootPlan {
        let mut plan = self.straight_stance_foot(leg, psi, at, lifts, first);
        let place = self.transforms[step];
        plan.ankle = place.apply(plan.ankle);
        plan.heading = place.yaw;
        plan
    }

    pub(super) fn straight_stance_foot(
        &self,
        leg: usize,
        psi: f64,
        at: f64,
        lifts: bool,
        first: bool,
    ) -> FootPlan {
        let g = &self.geometry[leg];
        let l = &self.gait.legs[leg];
        let shift = DVec3::new(0.0, 0.0, at);
        let flat = FootPlan {
            ankle: g.ankle0 + shift,
            foot: 0.0,
            toes: 0.0,
            support: Some(Support::Flat),
            heading: 0.0,
        };
        let lift = self.duty;
        let roll = l.ball.is_some() && l.toe.is_some();
        if psi < FOOT_FLAT && !first {
            let Some(heel0) = g.heel0 else { return flat };
            let f = FOOT_AT_HEEL_STRIKE * (1.0 - smooth(psi / FOOT_FLAT));
            return FootPlan {
                ankle: heel0 + shift - g.pitch(f, heel0 - g.ankle0),
                foot: f,
                toes: f,
                support: Some(Support::Heel),
                heading: 0.0,
            };
        }
        if !roll || !lifts || psi < HEEL_OFF {
            return flat;
        }
        let ball0 = g.ball0.expect("a ball");
        let toe0 = self.pos0(l.toe.expect("a toe"));
        let toe_roll = lift - 0.06;
        if psi < toe_roll {
            let f = FOOT_AT_TOE_ROLL * smooth((psi - HEEL_OFF) / (toe_roll - HEEL_OFF));
            return FootPlan {
                ankle: ball0 + shift - g.pitch(f, ball0 - g.ankle0),
                foot: f,
                toes: 0.0,
                support: Some(Support::Ball),
                heading: 0.0,
            };
        }
        let s = ((psi - toe_roll) / (lift - toe_roll)).min(1.0);
        let f = FOOT_AT_TOE_ROLL + (FOOT_AT_TOE_OFF - FOOT_AT_TOE_ROLL) * s;
        let toes = f - FOOT_AT_TOE_ROLL;
        let ball = toe0 + shift - g.pitch(toes, toe0 - ball0);
        FootPlan {
            ankle: ball - g.pitch(f, ball0 - g.ankle0),
            foot: f,
            toes,
            support: Some(Support::Toe),
            heading: 0.0,
        }
    }

    pub(super) fn pos0(&self, j: JointId) -> DVec3 {
        for g in &self.geometry {
            for &(p, at, _) in &g.foot {
                if p == j {
                    return at;
                }
            }
        }
        unreachable!("a foot joint")
    }

    pub(super) fn foot(&self, leg: usize, t: f64) -> FootPlan {
        match self.stance(leg, t) {
            Ok(st) => self.stance_foot(
                leg,
                (t - st.strike) / self.cycle,
                st.at,
                st.step,
                st.lifts,
                st.flat,
            ),
            Err(s) => {
                let first = self.swings[leg].first().is_some_and(|f| f.lift == s.lift);
                let start_strike = if first {
                    self.first_strike[leg]
                } else {
                    s.lift - self.duty * self.cycle
                };
                // A leg that lifts at the very start lifts a flat foot.
                let a = if first && s.lift <= 1e-9 {
                    self.stance_foot(leg, 0.0, s.from, s.from_step, false, true)
                } else {
                    self.stance_foot(
                        leg,
                        (s.lift - start_strike) / self.cycle,
                        s.from,
                        s.from_step,
                        true,
                        first,
                    )
                };
                let b = self.stance_foot(leg, 0.0, s.to, s.step, true, s.closing);
                let u = (t - s.lift) / (s.land - s.lift);
                let e = smooth(u);
                let g = &self.geometry[leg];
                let mut ankle = a.ankle.lerp(b.ankle, e);
                let foot = a.foot + (b.foot - a.foot) * e;
                let toes = a.toes + (b.toes - a.toes) * e;
                let leg_length = g.hip0.y - self.ground;
                ankle.y += 0.08 * leg_length * (std::f64::consts::PI * u).sin();
                // No foot joint below the ground.
                let lowest = self
                    .foot_points(leg, ankle, foot, toes)
                    .fold(f64::INFINITY, f64::min);
                if lowest < self.ground {
                    ankle.y += self.ground - lowest;
                }
                FootPlan {
                    ankle,
                    foot,
                    toes,
                    support: None,
                    heading: a.heading + (b.heading - a.heading) * e,
                }
            }
        }
    }

    pub(super) fn foot_points(
        &self,
        leg: usize,
        ankle: DVec3,
        foot: f64,
        toes: f64,
    ) -> impl Iterator<Item = f64> + '_ {
        let g = &self.geometry[leg];
        g.foot.iter().map(move |&(_, p0, carried)| {
            if carried {
                let b0 = g.ball0.expect("carried by a ball");
                let ball = ankle + g.pitch(foot, b0 - g.ankle0);
                (ball + g.pitch(toes, p0 - b0)).y
            } else {
                (ankle + g.pitch(foot, p0 - g.ankle0)).y
            }
        })
    }

    /// The ankle's angle during a swing: from its value at the lift to its value at the
    /// heel strike, each as the plan puts the leg then, kept inside the ankle's range.
    pub(super) fn swing_ankle(&self, leg: usize, t: f64, figure: &Figure) -> f64 {
        let Err(s) = self.stance(leg, t) else {
            return 0.0;
        };
        let angle_at = |time: f64, plan: FootPlan| {
            let g = &self.geometry[leg];
            let hip = self.hip_target(leg, time, self.height(time));
            let (thigh, knee) = g.solve(g.sagittal(plan.heading, plan.ankle - hip), 0.0, false);
            plan.foot - thigh - knee
        };
        let before = self.foot(leg, s.lift - 1e-9);
        let after = self.stance_foot(leg, 0.0, s.to, s.step, true, s.closing);
        let a = angle_at(s.lift, before);
        let b = angle_at(s.land, after);
        let e = smooth((t - s.lift) / (s.land - s.lift));
        let alpha = a + (b - a) * e;
        let (lo, hi) = ankle_range(figure, &self.gait.legs[leg]);
        alpha.clamp(lo, hi)
    }

    /// How high above the ground a swinging foot's lowest joint keeps at `t`.
    pub(super) fn clearance(&self, leg: usize, t: f64) -> f64 {
        let Err(s) = self.stance(leg, t) else {
            return 0.0;
        };
        let u = ((t - s.lift) / (s.land - s.lift)).clamp(0.0, 1.0);
        let g = &self.geometry[leg];
        0.03 * (g.hip0.y - self.ground) * (std::f64::consts::PI * u).sin()
    }

    /// The ball of the foot's angle during a swing.
    pub(super) fn swing_toes(&self, leg: usize, t: f64) -> f64 {
        let Err(s) = self.stance(leg, t) else {
            return 0.0;
        };
        let before = self.foot(leg, s.lift - 1e-9);
        let e = smooth((t - s.lift) / (s.land - s.lift));
        (before.toes - before.foot) * (1.0 - e)
    }

    /// The stance leg that carries the body at `t`: the one that landed last, unless
    /// another is rolling over its toe.
    pub(super) fn primary(&self, t: f64) -> Option<usize> {
        let mut best: Option<(usize, f64)> = None;
        for leg in 0..self.gait.legs.len() {
            if let Ok(Stance { strike, flat, .. }) = self.stance(leg, t) {
                if self.curvature == 0.0 && self.foot(leg, t).support == Some(Support::Toe) {
                    return Some(leg);
                }
                // The closing step's foot is set down beside the other, which still carries.
                let strike = if flat { strike - 1e6 } else { strike };
                // Within a group, the first leg listed.
                if best.is_none_or(|(_, s)| strike > s + 1e-9) {
                    best = Some((leg, strike));
                }
            }
        }
        best.map(|(l, _)| l)
    }
}
