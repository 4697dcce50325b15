//! Roles from structure, never from names: a figure's legs, feet, pelvis and arms, found
//! from its joint tree and its initial coordinates (docs/walking.md, "How the legs are
//! found").
//!
//! - The **ground** is the lowest joint at rest (the top node aside: it is a reference
//!   point); a **contact** is a joint within [`CONTACT_SHARE`] of the figure's height of it.
//! - A **leg** is a chain from the trunk down to the ground: from its top, each joint has
//!   exactly one child whose subtree reaches a contact, down to a *low end*: a contact
//!   leaf, or a joint where the contacts split (the toes of a foot) below
//!   [`FOOT_SHARE`] of the top's height. A split higher up is the trunk (the pelvis, a
//!   girdle), and each of its branches that reaches the ground is looked at in turn.
//! - In a leg: the **hip** is the highest joint that declares x (the axis every walk bends
//!   legs about), the **ankle** the highest x joint of the foot (the chain's part below
//!   [`FOOT_SHARE`] of the top's height), the **knee** the x joint between them nearest
//!   their mid-height. Below the ankle: the **toe** is the frontmost contact leaf, the
//!   **ball** the first x joint on the way to it, the **heel** the rearmost contact leaf
//!   behind the ankle. A foot whose contacts in front split into several branches (the
//!   dragon's claws) stands flat: no ball, toe or heel.
//! - **Sides and order** come from the coordinates (skel's +x is the figure's left, +z its
//!   front; docs/figures.md): a hip left of the hips' mean x is on the left, and each
//!   side's legs are ranked front to back by their hips' z.
//! - The **pelvis** is the legs' nearest common ancestor: the top node itself when the
//!   legs hang from it (an imported figure's hips start at its root).
//! - A foot that rolls (a ball and a toe) without a heel joint gets a **heel point** made
//!   from the foot ([`made_heel`]).
//! - An **arm** hangs from the trunk with no contacts and starts where a chain first stands
//!   clearly off the centre line (more than [`ARM_OFFSET_SHARE`] of the hips' mean offset:
//!   the human's clavicles, 2 cm off, do not count; its shoulders, 19 cm off, do): the
//!   **shoulder** is its first x joint, the **elbow** the next one below it.
//!
//! Nothing here recurses on the figure's depth: the tree is walked by id ranges and an
//! explicit stack.

use super::walk::Leg;
use skel_diagnostics::{number, Code, Diagnostic, Label};
use skel_model::{Axis, Figure, JointId};

/// A contact is within this share of the figure's height of the ground (2%: 3 cm for the
/// human, whose balls of the feet, 2 cm up, are the highest joint that would count; the
/// dragon's toes, 5 cm up under claws at 0, do not).
pub const CONTACT_SHARE: f64 = 0.02;
/// A leg's foot is its part below this share of the leg top's height: the human's ankle is
/// at 9% of its hip's height, the dragon's wrists at 16–18%, every knee above 50%.
pub const FOOT_SHARE: f64 = 1.0 / 3.0;
/// An arm stands off the centre line by more than this share of the hips' mean offset.
pub const ARM_OFFSET_SHARE: f64 = 0.5;
/// A foot without a heel joint gets a heel point this share of its ankle-to-toe length
/// (seen from above) behind the ankle: the bundled human's heel is 7 cm behind an ankle
/// 20 cm from the toe, where the rule would put it at 6.7 cm.
pub const HEEL_SHARE: f64 = 1.0 / 3.0;

/// Which side of the figure a limb is on.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Side {
    Left,
    Right,
}

impl Side {
    pub fn word(self) -> &'static str {
        match self {
            Side::Left => "left",
            Side::Right => "right",
        }
    }
}

/// A leg found from the structure.
#[derive(Clone, Debug, PartialEq)]
pub struct LegRoles {
    /// The chain's first joint below the trunk (the hip, or a rigid joint above it).
    pub top: JointId,
    /// Its hip, knee, ankle, and foot points where they exist, as the walk takes them; its
    /// `group` is the walk's (0 for the left leg or the first tripod, 1 for the other).
    pub leg: Leg,
    /// The joints on the ground at rest, in the leg's subtree.
    pub contacts: Vec<JointId>,
    pub side: Side,
    /// Place on its side, counted from the front (0).
    pub rank: usize,
}

/// A chain that reaches the ground but is not a leg, and why.
#[derive(Clone, Debug, PartialEq)]
pub struct NotALeg {
    pub top: JointId,
    pub end: JointId,
    pub why: String,
}

/// An arm found from the structure.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ArmRoles {
    pub shoulder: JointId,
    pub elbow: JointId,
    pub side: Side,
}

/// Everything found in a figure.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Roles {
    /// Left before right; on each side front to back.
    pub legs: Vec<LegRoles>,
    pub not_legs: Vec<NotALeg>,
    pub pelvis: Option<JointId>,
    /// Left before right.
    pub arms: Vec<ArmRoles>,
    /// The lowest joint at rest, its height (the ground), and the contact tolerance.
    pub lowest: Option<JointId>,
    pub ground: f64,
    pub tolerance: f64,
    /// False when the figure has no coordinates: then nothing can be found.
    pub placed: bool,
}

/// The heights above the ground, and which subtrees reach it.
struct Ground {
    height: Vec<f64>,
    contact: Vec<bool>,
    /// `reaches[j]`: some joint of `j`'s subtree is a contact.
    reaches: Vec<bool>,
}

impl Ground {
    fn of(figure: &Figure, roles: &mut Roles) -> Ground {
        let y: Vec<f64> = figure.positions.iter().map(|p| p[1]).collect();
        // The top node is a reference point, never a contact.
        let lowest =
            (1..figure.len() as JointId).min_by(|&a, &b| y[a as usize].total_cmp(&y[b as usize]));
        let ground = lowest.map_or(0.0, |j| y[j as usize]);
        let top = y.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let tolerance = CONTACT_SHARE * (top - ground).max(0.0);
        let height: Vec<f64> = y.iter().map(|v| v - ground).collect();
        let contact: Vec<bool> = (0..figure.len())
            .map(|j| j > 0 && height[j] <= tolerance)
            .collect();
        let mut reaches = contact.clone();
        // Pre-order: children come after their parents, so one backward pass suffices.
        for j in (1..figure.len()).rev() {
            if reaches[j] {
                reaches[figure.parent[j] as usize] = true;
            }
        }
        (roles.lowest, roles.ground, roles.tolerance) = (lowest, ground, tolerance);
        Ground {
            height,
            contact,
            reaches,
        }
    }

    fn contact_children<'a>(
        &'a self,
        figure: &'a Figure,
        j: JointId,
    ) -> impl Iterator<Item = JointId> + 'a {
        figure.children(j).filter(|&c| self.reaches[c as usize])
    }
}

/// Finds the roles of a checked figure's joints from its structure and coordinates. Never
/// fails: what it cannot find is absent (see [`Roles::walk_legs`] and friends for the
/// diagnostics a program gets).
pub fn find(figure: &Figure) -> Roles {
    let mut roles = Roles::default();
    if !figure.has_positions() || figure.len() < 2 {
        return roles;
    }
    roles.placed = true;
    let ground = Ground::of(figure, &mut roles);
    let (chains, trunk) = leg_chains(figure, &ground);
    for chain in chains {
        match leg_of(figure, &ground, &chain) {
            Ok(leg) => roles.legs.push(leg),
            Err(why) => roles.not_legs.push(NotALeg {
                top: chain[0],
                end: *chain.last().expect("a chain has a joint"),
                why,
            }),
        }
    }
    let centre = assign_sides(figure, &mut roles.legs);
    assign_groups(&mut roles.legs);
    roles.pelvis = pelvis_of(figure, &roles.legs);
    roles.arms = arms_of(figure, &ground, &trunk, &roles.legs, centre);
    roles
}

/// The chains from the trunk down to the ground (each from its top to its low end), and the
/// trunk's joints (the top node and every chain that splits high).
fn leg_chains(figure: &Figure, ground: &Ground) -> (Vec<Vec<JointId>>, Vec<JointId>) {
    let mut chains = Vec::new();
    let mut trunk = vec![0];
    let mut stack = vec![0];
    while let Some(j) = stack.pop() {
        for top in ground.contact_children(figure, j) {
            let chain = chain_down(figure, ground, top);
            let end = *chain.last().expect("a chain has a joint");
            let leaf = figure.children(end).next().is_none();
            let low = ground.height[end as usize] <= FOOT_SHARE * ground.height[top as usize];
            if leaf || low {
                chains.push(chain);
            } else {
                // A high split: the trunk. Its branches are looked at in turn.
                trunk.extend(&chain);
                stack.push(end);
            }
        }
    }
    // Source order, so that results do not depend on the stack's order.
    chains.sort_by_key(|c| c[0]);
    (chains, trunk)
}

/// From `top` down while exactly one child reaches the ground.
fn chain_down(figure: &Figure, ground: &Ground, top: JointId) -> Vec<JointId> {
    let mut chain = vec![top];
    let mut j = top;
    loop {
        let mut next = ground.contact_children(figure, j);
        match (next.next(), next.next()) {
            (Some(only), None) => {
                chain.push(only);
                j = only;
            }
            _ => return chain,
        }
    }
}

fn declares_x(figure: &Figure, j: JointId) -> bool {
    figure.axes[j as usize].get(Axis::X).is_some()
}

/// Hip, knee, ankle and foot of a chain, or what it lacks to be a leg. The side and rank
/// are set later, from all the legs.
fn leg_of(figure: &Figure, ground: &Ground, chain: &[JointId]) -> Result<LegRoles, String> {
    let h = |j: JointId| ground.height[j as usize];
    let name = |j: JointId| format!("`{}`", figure.name(j));
    let top = chain[0];
    let foot_below = FOOT_SHARE * h(top);
    // The ankle: the highest x joint of the foot part (the chain is ordered top down).
    let ankle = chain
        .iter()
        .position(|&j| h(j) <= foot_below && declares_x(figure, j))
        .ok_or_else(|| {
            format!(
                "no joint near the ground declares x (an ankle) below {}",
                name(top)
            )
        })?;
    let hip = chain[..ankle]
        .iter()
        .position(|&j| declares_x(figure, j))
        .ok_or_else(|| {
            format!(
                "no joint above the ankle {} declares x (a hip)",
                name(chain[ankle])
            )
        })?;
    let mid = (h(chain[hip]) + h(chain[ankle])) / 2.0;
    let knee = chain[hip + 1..ankle]
        .iter()
        .copied()
        .filter(|&j| declares_x(figure, j))
        .min_by(|&a, &b| (h(a) - mid).abs().total_cmp(&(h(b) - mid).abs()))
        .ok_or_else(|| {
            format!(
                "no joint between the hip {} and the ankle {} declares x (a knee)",
                name(chain[hip]),
                name(chain[ankle])
            )
        })?;
    let ankle = chain[ankle];
    let contacts: Vec<JointId> = figure
        .subtree(top)
        .filter(|&j| ground.contact[j as usize])
        .collect();
    let (ball, toe, heel) = foot_points(figure, chain, ankle, &contacts);
    Ok(LegRoles {
        top,
        leg: Leg {
            hip: chain[hip],
            knee,
            ankle,
            ball,
            toe,
            heel,
            group: 0,
        },
        contacts,
        side: Side::Left,
        rank: 0,
    })
}

/// Ball, toe and heel of a foot (None each where there is none), or all None for a foot
/// that stands flat: one whose contacts in front of the ankle lie on several branches.
fn foot_points(
    figure: &Figure,
    chain: &[JointId],
    ankle: JointId,
    contacts: &[JointId],
) -> (Option<JointId>, Option<JointId>, Option<JointId>) {
    let z = |j: JointId| figure.positions[j as usize][2];
    let leaf = |j: JointId| figure.children(j).next().is_none();
    let below_ankle = |j: JointId| figure.subtree(ankle).contains(&j) && j != ankle;
    let leaves: Vec<JointId> = contacts
        .iter()
        .copied()
        .filter(|&j| leaf(j) && below_ankle(j))
        .collect();
    let front: Vec<JointId> = leaves
        .iter()
        .copied()
        .filter(|&j| z(j) > z(ankle))
        .collect();
    // The branches split where the chain ends; a chain that ends in a leaf has none.
    let split = *chain.last().expect("a chain has a joint");
    if branches_holding(figure, split, &front) > 1 {
        return (None, None, None);
    }
    let toe = front.iter().copied().max_by(|&a, &b| z(a).total_cmp(&z(b)));
    let heel = leaves
        .iter()
        .copied()
        .filter(|&j| z(j) < z(ankle))
        .min_by(|&a, &b| z(a).total_cmp(&z(b)));
    let ball = toe.and_then(|t| {
        path_down(figure, ankle, t)
            .into_iter()
            .find(|&j| declares_x(figure, j))
    });
    (ball, toe, heel)
}

/// How many of `joint`'s children hold some of `leaves` (in pre-order): one pass over both,
/// since the children's subtrees are consecutive id ranges.
fn branches_holding(figure: &Figure, joint: JointId, leaves: &[JointId]) -> usize {
    let mut rest = leaves.iter().copied().peekable();
    let mut count = 0;
    for child in figure.children(joint) {
        let range = figure.subtree(child);
        let mut holds = false;
        while let Some(j) = rest.next_if(|&j| j < range.end) {
            holds |= range.contains(&j);
        }
        count += usize::from(holds);
    }
    count
}

/// The joints strictly between `from` and its descendant `to`, top down.
fn path_down(figure: &Figure, from: JointId, to: JointId) -> Vec<JointId> {
    let mut path = Vec::new();
    let mut j = figure.parent(to);
    while let Some(p) = j.filter(|&p| p != from) {
        path.push(p);
        j = figure.parent(p);
    }
    path.reverse();
    path
}

/// Sets each leg's side (its hip's x against the hips' mean, or the top node's for one
/// leg) and its rank on its side (front to back), orders them left before right and front
/// to back, and returns the centre's x. The hips, not the chains' tops: motion capture's
/// `lhipjoint` and `rhipjoint` both start at the root.
fn assign_sides(figure: &Figure, legs: &mut [LegRoles]) -> f64 {
    let p = |j: JointId| figure.positions[j as usize];
    if legs.is_empty() {
        return p(0)[0];
    }
    // One leg has no other to be beside: its side is against the top node's x.
    let centre = match legs {
        [_] => p(0)[0],
        _ => legs.iter().map(|l| p(l.leg.hip)[0]).sum::<f64>() / legs.len() as f64,
    };
    for leg in legs.iter_mut() {
        leg.side = if p(leg.leg.hip)[0] >= centre {
            Side::Left
        } else {
            Side::Right
        };
    }
    // Left first, then front (+z) to back; source order among equals.
    legs.sort_by(|a, b| {
        (a.side == Side::Right)
            .cmp(&(b.side == Side::Right))
            .then(p(b.leg.hip)[2].total_cmp(&p(a.leg.hip)[2]))
            .then(a.top.cmp(&b.top))
    });
    for side in [Side::Left, Side::Right] {
        for (rank, leg) in legs.iter_mut().filter(|l| l.side == side).enumerate() {
            leg.rank = rank;
        }
    }
    centre
}

/// The walk's groups, which swing together: a hexapod's tripods (left front, right middle
/// and left hind, then the others); otherwise the sides (left 0, right 1).
fn assign_groups(legs: &mut [LegRoles]) {
    let three_a_side = legs.len() == 6 && legs.iter().filter(|l| l.side == Side::Left).count() == 3;
    for leg in legs.iter_mut() {
        let side = usize::from(leg.side == Side::Right);
        leg.leg.group = if three_a_side {
            (side + leg.rank) % 2
        } else {
            side
        };
    }
}

/// The legs' nearest common ancestor: the top node itself when the legs hang from it (an
/// imported figure's hips start at its root).
fn pelvis_of(figure: &Figure, legs: &[LegRoles]) -> Option<JointId> {
    // Subtrees are id ranges: one that holds the first and the last leg top holds them all.
    let first = legs.iter().map(|l| l.top).min()?;
    let last = legs.iter().map(|l| l.top).max()?;
    let mut candidate = figure.parent(first)?;
    while !figure.subtree(candidate).contains(&last) {
        candidate = figure.parent(candidate)?;
    }
    Some(candidate)
}

/// The heel point of a foot that rolls (it has a ball and a toe) but has no heel joint:
/// on the ground (the height of the foot's lowest joint, the ankle included), straight
/// behind the ankle along the foot's direction seen from above (ankle to toe) by
/// [`HEEL_SHARE`] of that distance. A motion-capture foot is `foot toes toes_end`.
pub fn made_heel(figure: &Figure, ankle: JointId, toe: JointId) -> [f64; 3] {
    let p = |j: JointId| figure.positions[j as usize];
    let (a, t) = (p(ankle), p(toe));
    let lowest = figure
        .subtree(ankle)
        .map(|j| p(j)[1])
        .fold(f64::INFINITY, f64::min);
    let (dx, dz) = (t[0] - a[0], t[2] - a[2]);
    [a[0] - HEEL_SHARE * dx, lowest, a[2] - HEEL_SHARE * dz]
}

/// The arms: off-centre chains hanging from the trunk with no contacts, left first.
fn arms_of(
    figure: &Figure,
    ground: &Ground,
    trunk: &[JointId],
    legs: &[LegRoles],
    centre: f64,
) -> Vec<ArmRoles> {
    if legs.is_empty() {
        return Vec::new();
    }
    let x = |j: JointId| figure.positions[j as usize][0] - centre;
    let hips = legs.iter().map(|l| x(l.leg.hip).abs()).sum::<f64>() / legs.len() as f64;
    let off = |j: JointId| x(j).abs() > ARM_OFFSET_SHARE * hips;
    let mut arms = Vec::new();
    // Each joint is walked by one arm's search at most, so the work stays linear.
    let mut seen = vec![false; figure.len()];
    for &t in trunk {
        for branch in figure.children(t).filter(|&c| !ground.reaches[c as usize]) {
            // An arm starts where the branch first stands off the centre line.
            for j in figure.subtree(branch) {
                let parent_central = j == branch || !off(figure.parent[j as usize]);
                if off(j) && parent_central {
                    if let Some((shoulder, elbow)) = shoulder_and_elbow(figure, j, &mut seen) {
                        let side = if x(j) > 0.0 { Side::Left } else { Side::Right };
                        arms.push(ArmRoles {
                            shoulder,
                            elbow,
                            side,
                        });
                    }
                }
            }
        }
    }
    arms.sort_by_key(|a| (a.side == Side::Right, a.shoulder));
    arms
}

/// The first two joints that declare x on the single-child chain from `start`, walking no
/// joint another search has walked.
fn shoulder_and_elbow(
    figure: &Figure,
    start: JointId,
    seen: &mut [bool],
) -> Option<(JointId, JointId)> {
    let mut found = Vec::new();
    let mut j = start;
    loop {
        if std::mem::replace(&mut seen[j as usize], true) {
            return None;
        }
        if declares_x(figure, j) {
            found.push(j);
            if let [shoulder, elbow] = found[..] {
                return Some((shoulder, elbow));
            }
        }
        let mut children = figure.children(j);
        match (children.next(), children.next()) {
            (Some(only), None) => j = only,
            // The elbow may be where the chain branches (a wrist's fingers below it).
            _ => return None,
        }
    }
}

/// What a foot lacks of ball, toe and heel, in words ("no heel", "no ball or toe").
pub fn missing_foot_points(leg: &Leg) -> String {
    if leg.ball.is_none() && leg.toe.is_none() && leg.heel.is_none() {
        return "several toes in front, so it stands flat (as a tripod's foot)".to_string();
    }
    // A foot that rolls makes its heel (`made_heel`): only a ball or a toe can be missing.
    let missing: Vec<&str> = [(leg.ball, "ball"), (leg.toe, "toe")]
        .into_iter()
        .filter(|(j, _)| j.is_none())
        .map(|(_, n)| n)
        .collect();
    format!(
        "no {} (toe: the frontmost contact leaf below the ankle; ball: the first joint declaring x on the way to it)",
        missing.join(" or ")
    )
}

impl LegRoles {
    /// `left`, `right front`, `left middle`, `right hind`...: its side and, when its side has
    /// several legs, its place.
    pub fn place(&self, per_side: usize) -> String {
        let rank = match (per_side, self.rank) {
            (0 | 1, _) => return self.side.word().to_string(),
            (_, 0) => "front",
            (n, r) if r + 1 == n => "hind",
            _ => "middle",
        };
        format!("{} {rank}", self.side.word())
    }
}

impl Roles {
    fn side(&self, side: Side) -> Vec<&LegRoles> {
        self.legs.iter().filter(|l| l.side == side).collect()
    }

    /// The most legs on either side (for [`LegRoles::place`]).
    pub fn per_side(&self) -> usize {
        self.side(Side::Left)
            .len()
            .max(self.side(Side::Right).len())
    }

    /// The gait for the number of legs: `walk` for two, `tripod` for six.
    pub fn program(&self, figure: &Figure) -> Result<&'static str, Box<Diagnostic>> {
        match self.legs.len() {
            2 => self.walk_legs(figure, "walk").map(|_| "walk"),
            6 => self.tripods(figure).map(|_| "tripod"),
            _ => Err(self.refusal(
                figure,
                "walk",
                format!(
                    "skelsim walks figures with 2 legs (`walk`) or 6 (`tripod`): {}",
                    self.found(figure)
                ),
            )),
        }
    }

    /// The two legs of a biped, left then right, or why the figure is not one.
    pub fn walk_legs(
        &self,
        figure: &Figure,
        program: &str,
    ) -> Result<[&LegRoles; 2], Box<Diagnostic>> {
        let (left, right) = (self.side(Side::Left), self.side(Side::Right));
        match (&left[..], &right[..]) {
            ([l], [r]) => Ok([*l, *r]),
            _ => Err(self.refusal(
                figure,
                program,
                format!(
                    "`{program}` needs two legs, one on each side: {}",
                    self.found(figure)
                ),
            )),
        }
    }

    /// The two tripods of a hexapod (left front, right middle, left hind; then the others),
    /// or why the figure is not one.
    pub fn tripods(&self, figure: &Figure) -> Result<[[&LegRoles; 3]; 2], Box<Diagnostic>> {
        let (left, right) = (self.side(Side::Left), self.side(Side::Right));
        match (&left[..], &right[..]) {
            ([l0, l1, l2], [r0, r1, r2]) => Ok([[*l0, *r1, *l2], [*r0, *l1, *r2]]),
            _ => Err(self.refusal(
                figure,
                "tripod",
                format!(
                    "`tripod` needs six legs, three on each side: {}",
                    self.found(figure)
                ),
            )),
        }
    }

    /// The left and right arm (shoulder, elbow), when there is one on each side.
    pub fn arm_pair(&self) -> Option<[&ArmRoles; 2]> {
        match &self.arms[..] {
            [l, r] if l.side == Side::Left && r.side == Side::Right => Some([l, r]),
            _ => None,
        }
    }

    /// What was found, in words: "the figure has 1 leg (...)".
    pub fn found(&self, figure: &Figure) -> String {
        if !self.placed {
            return "the figure has no coordinates, and legs are found from them".to_string();
        }
        let per_side = self.per_side();
        let legs: Vec<String> = self
            .legs
            .iter()
            .map(|l| {
                let place = match self.legs.len() {
                    1 => String::new(),
                    _ => format!("{}: ", l.place(per_side)),
                };
                format!(
                    "{place}`{}` `{}` `{}`",
                    figure.name(l.leg.hip),
                    figure.name(l.leg.knee),
                    figure.name(l.leg.ankle)
                )
            })
            .collect();
        let mut text = format!(
            "the figure has {}",
            skel_diagnostics::count(self.legs.len() as u64, "leg")
        );
        if !legs.is_empty() {
            text.push_str(&format!(" ({})", legs.join("; ")));
        }
        if self.legs.len() == 4 {
            text.push_str("; the quadruped gait is not built yet");
        }
        text
    }

    /// A refusal pointing at the figure's files: at each leg found (or, with none, at the top
    /// node), at the chains that reach the ground without being legs, and at the ground. Its
    /// help shows how `program`'s call names the joints itself.
    pub fn refusal(&self, figure: &Figure, program: &str, message: String) -> Box<Diagnostic> {
        let primary = match self.legs.first() {
            Some(l) => Label::new(
                figure.placed_at[l.top as usize],
                "a leg from here down to the ground",
            ),
            None => Label::new(
                figure.placed_at[0],
                "no chain from here reaches the ground as a leg",
            ),
        };
        let mut d = Diagnostic::new(Code::RolesNotFound, message, primary);
        for l in self.legs.iter().skip(1) {
            d = d.with_secondary(figure.placed_at[l.top as usize], "a leg");
        }
        for n in &self.not_legs {
            d = d.with_secondary(
                figure.placed_at[n.top as usize],
                format!(
                    "reaches the ground at `{}` but is not a leg: {}",
                    figure.name(n.end),
                    n.why
                ),
            );
        }
        if let Some(span) = self.lowest.and_then(|j| figure.coords_at[j as usize]) {
            d = d.with_secondary(
                span,
                format!(
                    "the lowest joint at rest: the ground is y = {}, contacts within {}",
                    number(self.ground),
                    number(self.tolerance)
                ),
            );
        }
        Box::new(d.with_help(format!(
            "legs are found from the tree and the coordinates, not the names (docs/walking.md); \
             name the joints in a script to choose them yourself (`{}`)",
            naming_example(program)
        )))
    }
}

/// How a call of `program` names its legs' joints itself.
fn naming_example(program: &str) -> &'static str {
    match program {
        "kneebend" => "kneebend depth 20 ankles LEFT RIGHT knees LEFT RIGHT hips LEFT RIGHT",
        "tripod" => "tripod legs HIP KNEE ANKLE ... (six legs: the first tripod, then the second)",
        _ => "walk left HIP KNEE ANKLE BALL TOE HEEL right ...",
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use skel_diagnostics::FileId;

    /// A checked figure from a skeleton and its coordinates, which must be clean.
    fn figure(skel: &str, coords: &str) -> Figure {
        let mut checked = skel_model::check_skeleton(skel, FileId(0));
        skel_model::apply_coords_text(&mut checked, coords, FileId(1));
        assert!(!checked.has_errors(), "{:?}", checked.diagnostics);
        checked.figure
    }

    fn name(figure: &Figure, j: Option<JointId>) -> &str {
        j.map_or("-", |j| figure.name(j))
    }

    /// A leg as `side rank: hip knee ankle ball toe heel`.
    fn leg_text(figure: &Figure, l: &LegRoles) -> String {
        let n = |j| name(figure, j);
        format!(
            "{} {}: {} {} {} {} {} {}",
            l.side.word(),
            l.rank,
            n(Some(l.leg.hip)),
            n(Some(l.leg.knee)),
            n(Some(l.leg.ankle)),
            n(l.leg.ball),
            n(l.leg.toe),
            n(l.leg.heel)
        )
    }

    /// A foot below `ankle` at (x, z): ball and toe ahead, heel behind; joint names from
    /// `p` (the prefix), in the skeleton's words and its coordinates.
    fn foot(p: &str, x: f64) -> (String, String) {
        let skel = format!("begin {p}a ({p}b {p}t) ({p}e) end");
        let coords =
            format!("{p}a: {x} 0.08 0; {p}b: {x} 0.02 0.14; {p}t: {x} 0 0.2; {p}e: {x} 0 -0.07;\n");
        (skel, coords)
    }

    /// Two legs hung from `trunk`, the right one described first, every name meaningless.
    fn biped() -> Figure {
        let (lf, lc) = foot("q", 0.1);
        let (rf, rc) = foot("w", -0.1);
        let skel = format!(
            "qh: x -120 30; qk: x 0 135; qa: x -20 50; qb: x -70 45;\n\
             wh: x -120 30; wk: x 0 135; wa: x -20 50; wb: x -70 45;\n\
             trunk: x -30 30 y -30 30 z -30 30;\n\
             c1: z -10 10; s1: x -90 90; e1: x -90 0; c2: z -10 10; s2: x -90 90; e2: x -90 0;\n\
             begin body begin trunk\n\
               (wh wk {rf})\n\
               (qh qk {lf})\n\
               begin top (c1 s1 e1 h1) (c2 s2 e2 h2) (nod) end\n\
             end end"
        );
        let coords = format!(
            "body: 0 1 0; trunk: 0 0.92 0; top: 0 1.45 0; nod: 0 1.6 0;\n\
             c1: 0.02 1.42 0; s1: 0.19 1.44 0; e1: 0.2 1.13 0; h1: 0.22 0.87 0;\n\
             c2: -0.02 1.42 0; s2: -0.19 1.44 0; e2: -0.2 1.13 0; h2: -0.22 0.87 0;\n\
             qh: 0.1 0.92 0; qk: 0.1 0.5 0; wh: -0.1 0.92 0; wk: -0.1 0.5 0;\n{lc}{rc}"
        );
        figure(&skel, &coords)
    }

    #[test]
    fn a_biped_is_found_from_its_structure_and_coordinates_not_its_names() {
        let f = biped();
        let roles = find(&f);
        let legs: Vec<String> = roles.legs.iter().map(|l| leg_text(&f, l)).collect();
        // Left (+x) first although the right leg is described first.
        assert_eq!(
            legs,
            ["left 0: qh qk qa qb qt qe", "right 0: wh wk wa wb wt we"]
        );
        assert_eq!(name(&f, roles.pelvis), "trunk");
        // The clavicles, 2 cm off the centre line, are not the shoulders.
        let arms: Vec<String> = roles
            .arms
            .iter()
            .map(|a| {
                format!(
                    "{} {} {}",
                    a.side.word(),
                    f.name(a.shoulder),
                    f.name(a.elbow)
                )
            })
            .collect();
        assert_eq!(arms, ["left s1 e1", "right s2 e2"]);
        assert_eq!(roles.program(&f).unwrap(), "walk");
    }

    #[test]
    fn the_hip_is_the_highest_joint_that_declares_x_and_the_knee_the_one_nearest_mid_height() {
        // A rigid joint above the hip (as motion capture's `lhipjoint`), and a second x
        // joint in the thigh: the knee is the one nearest half-way down.
        let skel = "hip: x -90 90; mid: x 0 10; knee: x 0 135; ankle: x -20 50;\n\
                    begin body (joint hip mid knee ankle toe) end";
        let coords = "body: 0 1 0; joint: 0 0.95 0; hip: 0 0.9 0; mid: 0 0.75 0; knee: 0 0.5 0;\n\
                      ankle: 0 0.08 0; toe: 0 0 0.15;";
        let f = figure(skel, coords);
        let roles = find(&f);
        assert_eq!(roles.legs.len(), 1);
        let l = &roles.legs[0];
        assert_eq!(
            [l.top, l.leg.hip, l.leg.knee, l.leg.ankle].map(|j| f.name(j)),
            ["joint", "hip", "knee", "ankle"]
        );
        // No heel behind the ankle, and no joint declaring x between the ankle and the toe.
        assert_eq!(
            (l.leg.ball, name(&f, l.leg.toe), l.leg.heel),
            (None, "toe", None)
        );
    }

    /// Motion capture's legs start with a rigid joint at the root (`lhipjoint`, `rhipjoint`
    /// at the same place): the sides come from the hips below them.
    #[test]
    fn sides_come_from_the_hips_not_from_rigid_joints_above_them() {
        let skel =
            "lf: x -90 90; lt: x 0 135; la: x -20 50; rf: x -90 90; rt: x 0 135; ra: x -20 50;\n\
                    begin body (rj rf rt ra rs) (lj lf lt la ls) end";
        let coords = "body: 0 1 0; lj: 0 1 0; rj: 0 1 0;\n\
                      lf: 0.1 0.9 0; lt: 0.1 0.5 0; la: 0.1 0.08 0; ls: 0.1 0 0.15;\n\
                      rf: -0.1 0.9 0; rt: -0.1 0.5 0; ra: -0.1 0.08 0; rs: -0.1 0 0.15;";
        let f = figure(skel, coords);
        let roles = find(&f);
        let legs: Vec<String> = roles.legs.iter().map(|l| leg_text(&f, l)).collect();
        assert_eq!(
            legs,
            ["left 0: lf lt la - ls -", "right 0: rf rt ra - rs -"]
        );
        // They hang from the top node itself: it is the pelvis.
        assert_eq!(roles.pelvis, Some(0));
    }

    #[test]
    fn a_foot_with_several_toes_in_front_stands_flat() {
        let skel = "hip: x -90 90; knee: x 0 135; ankle: x -20 50; t1: x -45 60; t2: x -45 60;\n\
                    begin body (hip knee begin ankle (t1 c1) (t2 c2) end) end";
        let coords = "body: 0 1 0; hip: 0 1 0; knee: 0 0.5 0; ankle: 0 0.2 0;\n\
                      t1: -0.05 0.05 0.15; c1: -0.05 0 0.3; t2: 0.05 0.05 0.15; c2: 0.05 0 0.3;";
        let f = figure(skel, coords);
        let l = &find(&f).legs[0];
        assert_eq!(f.name(l.leg.ankle), "ankle");
        assert_eq!((l.leg.ball, l.leg.toe, l.leg.heel), (None, None, None));
    }

    /// Six legs in three pairs, front to back; every foot a single claw.
    fn hexapod(pairs: &[(f64, &str)]) -> Figure {
        let mut decls = String::new();
        let mut limbs = String::new();
        let mut coords = String::from("body: 0 1.2 0; girdle: 0 1.2 0;\n");
        for &(z, tag) in pairs {
            for (x, side) in [(0.3, "p"), (-0.3, "s")] {
                let n = format!("{side}{tag}");
                decls.push_str(&format!("{n}1: x -90 90; {n}2: x 0 150; {n}3: x -60 45;\n"));
                limbs.push_str(&format!("({n}1 {n}2 {n}3 {n}4)\n"));
                coords.push_str(&format!(
                    "{n}1: {x} 1.2 {z}; {n}2: {x} 0.7 {z}; {n}3: {x} 0.2 {z}; {n}4: {x} 0 {};\n",
                    z + 0.2
                ));
            }
        }
        figure(
            &format!("{decls}begin body begin girdle {limbs} end end"),
            &coords,
        )
    }

    #[test]
    fn a_hexapod_s_tripods_alternate_sides_from_the_front() {
        // Described hind pair first: the order comes from z, not the source.
        let f = hexapod(&[(-1.0, "x"), (1.0, "y"), (0.0, "z")]);
        let roles = find(&f);
        let [a, b] = roles.tripods(&f).unwrap();
        let hips = |t: [&LegRoles; 3]| t.map(|l| f.name(l.leg.hip).to_string());
        assert_eq!(hips(a), ["py1", "sz1", "px1"]);
        assert_eq!(hips(b), ["sy1", "pz1", "sx1"]);
        assert_eq!(roles.program(&f).unwrap(), "tripod");
        assert_eq!(roles.legs[1].place(roles.per_side()), "left middle");
        let groups: Vec<usize> = roles.legs.iter().map(|l| l.leg.group).collect();
        assert_eq!(groups, [0, 1, 0, 1, 0, 1], "left f m h, then right f m h");
        assert!(roles.arms.is_empty());
    }

    #[test]
    fn four_legs_or_one_are_refused_saying_what_was_found() {
        let f = hexapod(&[(1.0, "f"), (-1.0, "h")]);
        let d = find(&f).program(&f).unwrap_err();
        assert_eq!(d.code, Code::RolesNotFound);
        assert!(
            d.message
                .contains("the figure has 4 legs (left front: `pf1` `pf2` `pf3`;"),
            "{}",
            d.message
        );
        assert!(
            d.message.contains("the quadruped gait is not built yet"),
            "{}",
            d.message
        );
        // It points at the first leg's place in the skeleton, and at the ground's joint.
        assert_eq!(
            d.primary.span,
            f.placed_at[f.joint("pf1").unwrap() as usize]
        );
        assert!(d
            .secondary
            .iter()
            .any(|l| Some(l.span) == f.coords_at[find(&f).lowest.unwrap() as usize]));
        let one = figure(
            "hip: x -90 90; knee: x 0 135; ankle: x -20 50; begin body (hip knee ankle toe) end",
            "body: 0 1 0; hip: 0 0.9 0; knee: 0 0.5 0; ankle: 0 0.08 0; toe: 0 0 0.15;",
        );
        let d = find(&one).program(&one).unwrap_err();
        assert!(
            d.message
                .ends_with("the figure has 1 leg (`hip` `knee` `ankle`)"),
            "{}",
            d.message
        );
        let d = find(&one).walk_legs(&one, "walk").unwrap_err();
        assert!(
            d.message
                .starts_with("`walk` needs two legs, one on each side"),
            "{}",
            d.message
        );
        // Each program's help shows its own call.
        let help = |d: Box<Diagnostic>| d.help.unwrap_or_default();
        let kneebend = help(find(&one).walk_legs(&one, "kneebend").unwrap_err());
        assert!(
            kneebend.contains("(`kneebend depth 20 ankles"),
            "{kneebend}"
        );
        let tripod = help(find(&one).tripods(&one).unwrap_err());
        assert!(tripod.contains("(`tripod legs HIP KNEE ANKLE"), "{tripod}");
        assert!(help(d).contains("(`walk left HIP KNEE ANKLE"));
    }

    #[test]
    fn a_chain_to_the_ground_without_joints_that_bend_is_not_a_leg() {
        let f = figure(
            "begin body (a b c) end",
            "body: 0 1 0; a: 0 0.9 0; b: 0 0.5 0; c: 0 0 0;",
        );
        let roles = find(&f);
        assert!(roles.legs.is_empty());
        assert_eq!(roles.not_legs.len(), 1);
        assert!(
            roles.not_legs[0].why.contains("declares x (an ankle)"),
            "{:?}",
            roles.not_legs
        );
        let d = roles.program(&f).unwrap_err();
        assert_eq!(d.primary.span, f.placed_at[0]);
        assert!(d
            .secondary
            .iter()
            .any(|l| l.message.contains("is not a leg")));
    }

    #[test]
    fn a_figure_without_coordinates_has_no_roles_and_says_why() {
        let checked = skel_model::check_skeleton("begin body (a b) end", FileId(0));
        let roles = find(&checked.figure);
        assert!(!roles.placed && roles.legs.is_empty());
        let d = roles.program(&checked.figure).unwrap_err();
        assert!(d.message.contains("no coordinates"), "{}", d.message);
    }
}
