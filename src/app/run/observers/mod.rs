//! The observers of a run, registered here in the order they run at the end of a step.
//!
//! An observer is one file of this folder: a unit struct implementing [`RunObserver`] — its
//! cadence and what it reads ([`RunObserver::declare`]), the append-only file it writes if
//! any, with its header ([`RunObserver::create`], [`RunObserver::reopen`]), and what it
//! records ([`RunObserver::run`]) — plus one line in the registry below,
//! `Name => file::Struct,`. From that line the macro makes the module, the [`Observer`] key (its position is the run order), the run's declarations
//! (from which [`crate::sim::schedule::ObserverSchedule::plan`] derives each step's plan, fused or
//! not), the streams a fresh run creates and a resume reopens, and the dispatch. Nothing else
//! lists the observers, so a new one cannot be half added.
//!
//! The watchdog, the adaptive stop, the checkpoint and the end are declared here like the
//! others, but the step loop acts on them itself (they may end the run): their `run` is the
//! default, nothing.

use super::{RunError, RunOptions, Runner};
use crate::output::csv::CsvStream;
use crate::scene::schema::Scene;
use crate::sim::Sim;
use crate::sim::schedule::{Cadence, Declared, Needs, ObserverKey, ObserverSchedule, StepPlan};

/// One observer of a run.
trait RunObserver {
    /// The file it appends to (also the key of its length in a checkpoint), if any.
    const STREAM: Option<&'static str> = None;

    /// Its cadence and what it reads in this run; `None`: the scene does not configure it,
    /// and it never runs.
    fn declare(r: &Runner) -> Option<(Cadence, Needs)>;

    /// Its stream of a fresh run, created with its header (`None`: this scene writes none).
    fn create(
        _scene: &Scene,
        _sim: &Sim,
        _opts: &RunOptions,
    ) -> Result<Option<CsvStream>, RunError> {
        Ok(None)
    }

    /// Its stream of a resumed run, cut back to `len`, its length at the checkpoint.
    fn reopen(
        _scene: &Scene,
        _sim: &Sim,
        _opts: &RunOptions,
        _len: u64,
    ) -> Result<Option<CsvStream>, RunError> {
        Ok(None)
    }

    /// What it records at the end of a step its cadence selects.
    fn run(_r: &mut Runner) -> Result<(), RunError> {
        Ok(())
    }
}

macro_rules! registry {
    ($($(#[doc = $doc:expr])* $name:ident => $file:ident :: $ty:ident,)*) => {
        $(mod $file;)*
        /// The observers of a run; the declaration order is the run order.
        #[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
        pub(super) enum Observer {
            $($(#[doc = $doc])* $name,)*
        }

        impl ObserverKey for Observer {
            const ALL: &'static [Observer] = &[$(Observer::$name,)*];
            fn index(self) -> usize {
                self as usize
            }
        }

        impl Observer {
            /// The file it appends to, if any.
            pub(super) fn stream(self) -> Option<&'static str> {
                match self {
                    $(Observer::$name => <$file::$ty as RunObserver>::STREAM,)*
                }
            }
        }

        /// The streams of a fresh run, in registry order.
        pub(super) fn create_streams(
            scene: &Scene,
            sim: &Sim,
            opts: &RunOptions,
        ) -> Result<super::Streams, RunError> {
            let mut s = super::Streams::default();
            $(s.insert(Observer::$name, <$file::$ty as RunObserver>::create(scene, sim, opts)?);)*
            Ok(s)
        }

        /// The streams of a resumed run, each cut back to its length at the checkpoint
        /// (`len` of its file name).
        pub(super) fn reopen_streams(
            scene: &Scene,
            sim: &Sim,
            opts: &RunOptions,
            len: &dyn Fn(&str) -> u64,
        ) -> Result<super::Streams, RunError> {
            let mut s = super::Streams::default();
            $(s.insert(
                Observer::$name,
                <$file::$ty as RunObserver>::reopen(
                    scene,
                    sim,
                    opts,
                    <$file::$ty as RunObserver>::STREAM.map_or(0, len),
                )?,
            );)*
            Ok(s)
        }

        impl Runner<'_> {
            /// Every observer this run configures, with its cadence and what it reads: the one
            /// declaration from which the plan of each step derives.
            pub(super) fn declare(&self) -> ObserverSchedule<Observer> {
                let mut v = Vec::new();
                $(if let Some((c, n)) = <$file::$ty as RunObserver>::declare(self) {
                    v.push(Declared::new(Observer::$name, c, n));
                })*
                ObserverSchedule::new(v)
            }

            /// Run the observers of `plan`, in order.
            pub(super) fn observe(&mut self, plan: &StepPlan<Observer>) -> Result<(), RunError> {
                // the plan's promise: an unfused step leaves a synchronous state for its observers
                assert!(plan.fused || self.sim.phase.synchronous());
                if plan.diagnostics {
                    let (ov, _) = self.sim.forces.max_overlap();
                    self.obs.max_overlap = self.obs.max_overlap.max(ov);
                }
                for o in plan.due() {
                    match o {
                        $(Observer::$name => <$file::$ty as RunObserver>::run(self)?,)*
                    }
                }
                Ok(())
            }
        }
    };
}

// The registry: one line per observer, in run order.
registry! {
    /// Overlap and finiteness checks (`watchdog`); a failure ends the run.
    Watchdog => watchdog::Watchdog,
    /// A `thermo.csv` row.
    Thermo => thermo::Thermo,
    /// A `tether.csv` row (the spring force and height of the last evaluation).
    TetherRow => tether_row::TetherRow,
    /// The mean spring force over the averaging window (every step from its start).
    SpringMean => spring_mean::SpringMean,
    /// A sample of the slab profiles (`profiles.csv`).
    SlabProfile => slab_profile::SlabProfile,
    /// A VTK frame and/or a dump frame.
    Frames => frames::Frames,
    /// A contact frame (`contacts.dump`).
    ContactFrames => contact_frames::ContactFrames,
    /// The coarse-graining probes (CG profiles, point probe, w study).
    Probes => probes::Probes,
    /// The intruders' radical Voronoi solid fraction φ_I (`phi_i.csv`).
    IntruderCell => intruder_cell::IntruderCell,
    /// The settled height and bulk fraction, once, at the end of settling.
    Settled => settled::Settled,
    /// The adaptive stop (`time.until_se`): checked at fixed step multiples only.
    AdaptiveStop => adaptive_stop::AdaptiveStop,
    /// A checkpoint requested at run time (the wall clock, a signal).
    Checkpoint => checkpoint::Checkpoint,
    /// The last step of the run (final checkpoint and summary).
    End => end::End,
}

#[cfg(test)]
mod tests {
    use super::Observer;
    use crate::sim::schedule::ObserverKey;

    /// `src/sim/schedule/mod.rs`, the page that shows the order of every system, lists the
    /// observers in registry order: "IntruderCell" is "intruder cell" there.
    #[test]
    fn the_schedule_page_lists_the_registry_in_order() {
        let page = include_str!("../../../sim/schedule/mod.rs");
        let table = &page[page.find("in this order").expect("the observers' table")..];
        // the rows: a name, then its description after a run of spaces
        let names: Vec<String> = table
            .lines()
            .map(|l| l.trim_start_matches("//!").trim())
            .take_while(|l| !l.starts_with("```"))
            .filter_map(|l| l.split_once("   ").map(|(n, _)| n.trim().to_string()))
            .collect();
        let want: Vec<String> = Observer::ALL
            .iter()
            .map(|o| {
                let d = format!("{o:?}");
                let mut w = String::new();
                for (k, c) in d.chars().enumerate() {
                    if c.is_uppercase() && k > 0 {
                        w.push(' ');
                    }
                    w.extend(c.to_lowercase());
                }
                w
            })
            .collect();
        assert_eq!(names, want);
    }

    /// Each stream is one observer's (a checkpoint records the lengths by file name).
    #[test]
    fn stream_names_are_distinct() {
        let names: Vec<&str> = Observer::ALL.iter().filter_map(|o| o.stream()).collect();
        let mut d = names.clone();
        d.sort_unstable();
        d.dedup();
        assert_eq!(d.len(), names.len(), "{names:?}");
        assert!(names.contains(&"thermo.csv") && names.contains(&"tether.csv"));
    }
}
