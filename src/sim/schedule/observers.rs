//! The observers of a run, each declared once with its cadence and what it reads, and the plan
//! of every step derived from those declarations alone.
//!
//! An observer runs at the end of step k exactly when its [`Cadence`] is due at k, and the
//! same declaration decides whether step k may be fused: a step is fused only when no
//! observer due at its end reads the state or needs the contact pass's diagnostics. There is
//! no second list to keep in step, so adding an observer cannot break the fusion.
//!
//! Invariant (tested below and by `tests/fused_step.rs`, `tests/bit_identity.rs`): an
//! observer that reads positions, velocities or forces ([`Needs::STATE`] or stronger) never
//! sees a fused step's half-done state.

/// The key of an observer: a fieldless enum whose declaration order is the run order. The
/// run's observers are registered in `app::run::observers` (one line each), which generates
/// that enum; this module only needs to index and list it.
pub trait ObserverKey: Copy + Eq + Ord + std::fmt::Debug + 'static {
    /// Every observer, in run order (`ALL[k].index() == k`; at most 64).
    const ALL: &'static [Self];
    /// Its position in [`Self::ALL`].
    fn index(self) -> usize;
}

/// When an observer runs: at the end of the steps its cadence selects (step numbers count
/// from t = 0, so a resumed run observes the same steps as an uninterrupted one).
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Cadence {
    /// The end of every step k ≥ `from` with k a multiple of `every`.
    Every { every: u64, from: u64 },
    /// The end of step k only.
    At(u64),
    /// The end of a step the runner requests before it starts (wall clock, a signal).
    OnRequest,
    /// Any of these.
    Any(Vec<Cadence>),
}

impl Cadence {
    /// Every `every` steps from t = 0.
    pub fn every(every: u64) -> Cadence {
        Cadence::Every { every, from: 0 }
    }

    /// Whether the cadence selects the end of step `step`; `requested`: the runner asked for
    /// an on-request observer at this step.
    pub fn due(&self, step: u64, requested: bool) -> bool {
        match self {
            Cadence::Every { every, from } => step >= *from && step.is_multiple_of(*every),
            Cadence::At(k) => step == *k,
            Cadence::OnRequest => requested,
            Cadence::Any(v) => v.iter().any(|c| c.due(step, requested)),
        }
    }
}

/// What an observer reads at the end of a step.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Needs {
    /// Positions, velocities or forces of one instant: the step must not be fused.
    pub state: bool,
    /// The contact pass's diagnostics (overlaps, contact counts and recorded contacts); they
    /// are computed only on unfused steps.
    pub diagnostics: bool,
}

impl Needs {
    /// Only what the step computed on the side (the tether's force and height).
    pub const STEP_RESULTS: Needs = Needs {
        state: false,
        diagnostics: false,
    };
    /// A synchronous state.
    pub const STATE: Needs = Needs {
        state: true,
        diagnostics: false,
    };
    /// A synchronous state and the contact diagnostics of its force evaluation.
    pub const STATE_AND_CONTACTS: Needs = Needs {
        state: true,
        diagnostics: true,
    };
}

/// One observer's declaration.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Declared<O> {
    pub observer: O,
    pub cadence: Cadence,
    pub needs: Needs,
}

impl<O> Declared<O> {
    pub fn new(observer: O, cadence: Cadence, needs: Needs) -> Declared<O> {
        Declared {
            observer,
            cadence,
            needs,
        }
    }
}

/// What one step does at its end, derived from the declarations.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct StepPlan<O> {
    /// The step's end may be fused with the next step's start.
    pub fused: bool,
    /// The contact pass records its diagnostics.
    pub diagnostics: bool,
    /// Bit `o.index()`: `o` runs.
    due: u64,
    key: std::marker::PhantomData<O>,
}

impl<O: ObserverKey> StepPlan<O> {
    /// Whether `o` runs at the end of this step.
    pub fn runs(&self, o: O) -> bool {
        (self.due >> o.index()) & 1 == 1
    }

    /// The observers that run, in their order.
    pub fn due(&self) -> impl Iterator<Item = O> + '_ {
        O::ALL.iter().copied().filter(|&o| self.runs(o))
    }
}

/// The declared observers of a run.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ObserverSchedule<O> {
    list: Vec<Declared<O>>,
}

impl<O: ObserverKey> ObserverSchedule<O> {
    /// The observers a run declares (at most one declaration each; an observer the scene
    /// does not configure is left out).
    pub fn new(list: Vec<Declared<O>>) -> ObserverSchedule<O> {
        assert!(O::ALL.len() <= 64, "at most 64 observers");
        let mut seen = 0u64;
        for d in &list {
            let bit = 1u64 << d.observer.index();
            assert!(seen & bit == 0, "{:?} declared twice", d.observer);
            seen |= bit;
        }
        ObserverSchedule { list }
    }

    /// The plan of the end of step `step`; `requested`: an on-request observer (the
    /// checkpoint) is wanted there.
    pub fn plan(&self, step: u64, requested: bool) -> StepPlan<O> {
        let mut due = 0u64;
        let (mut state, mut diagnostics) = (false, false);
        for d in &self.list {
            if d.cadence.due(step, requested) {
                due |= 1u64 << d.observer.index();
                state |= d.needs.state;
                diagnostics |= d.needs.diagnostics;
            }
        }
        StepPlan {
            fused: !(state || diagnostics),
            diagnostics,
            due,
            key: std::marker::PhantomData,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// A stand-in for the run's registry: 13 observers, the last two on request and at the end.
    #[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
    enum K {
        A,
        B,
        C,
        D,
        E,
        F,
        G,
        H,
        I,
        J,
        L,
        Request,
        End,
    }

    const COUNT: usize = 13;

    impl ObserverKey for K {
        const ALL: &'static [K] = &[
            K::A,
            K::B,
            K::C,
            K::D,
            K::E,
            K::F,
            K::G,
            K::H,
            K::I,
            K::J,
            K::L,
            K::Request,
            K::End,
        ];
        fn index(self) -> usize {
            self as usize
        }
    }

    #[test]
    fn cadences_select_their_steps() {
        let c = Cadence::Every {
            every: 10,
            from: 25,
        };
        let due: Vec<u64> = (0..60).filter(|&k| c.due(k, false)).collect();
        assert_eq!(due, vec![30, 40, 50]);
        assert!(Cadence::At(7).due(7, false) && !Cadence::At(7).due(8, false));
        assert!(Cadence::OnRequest.due(3, true) && !Cadence::OnRequest.due(3, false));
        let any = Cadence::Any(vec![Cadence::At(3), Cadence::every(5)]);
        assert_eq!(
            (0..11).filter(|&k| any.due(k, false)).collect::<Vec<_>>(),
            vec![0, 3, 5, 10]
        );
    }

    #[test]
    #[should_panic(expected = "declared twice")]
    fn an_observer_is_declared_once() {
        ObserverSchedule::new(vec![
            Declared::new(K::B, Cadence::every(2), Needs::STATE),
            Declared::new(K::B, Cadence::every(3), Needs::STATE),
        ]);
    }

    fn needs_of(k: u8) -> Needs {
        [Needs::STEP_RESULTS, Needs::STATE, Needs::STATE_AND_CONTACTS][k as usize % 3]
    }

    proptest! {
        /// The plan of a step runs exactly the observers whose cadence is due, and the step
        /// is fused exactly when none of them reads the state or the diagnostics.
        #[test]
        fn the_plan_follows_the_declarations(
            decl in proptest::collection::vec((0usize..COUNT, 1u64..20, 0u64..50, 0u8..3), 0..12),
            step in 0u64..200,
            requested: bool,
        ) {
            let mut seen = [false; COUNT];
            let list: Vec<Declared<K>> = decl
                .iter()
                .filter(|d| !std::mem::replace(&mut seen[d.0], true))
                .map(|&(o, every, from, n)| {
                    let cadence = if o == K::Request as usize {
                        Cadence::OnRequest
                    } else {
                        Cadence::Every { every, from }
                    };
                    Declared::new(K::ALL[o], cadence, needs_of(n))
                })
                .collect();
            let s = ObserverSchedule::new(list.clone());
            let p = s.plan(step, requested);
            let mut sync = false;
            for d in &list {
                let due = d.cadence.due(step, requested);
                prop_assert_eq!(p.runs(d.observer), due);
                if due {
                    sync |= d.needs.state || d.needs.diagnostics;
                    prop_assert!(!d.needs.diagnostics || p.diagnostics);
                }
            }
            prop_assert_eq!(p.fused, !sync);
            let undeclared = K::ALL.iter().filter(|o| !list.iter().any(|d| d.observer == **o));
            for o in undeclared {
                prop_assert!(!p.runs(*o));
            }
            let order: Vec<K> = p.due().collect();
            prop_assert!(order.windows(2).all(|w| w[0] < w[1]));
        }
    }
}
