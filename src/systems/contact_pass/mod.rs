//! The contact pass: the lists' contacts evaluated with the scene's law in force blocks on
//! the thread team (`forces.rs`: the threaded block pass), the candidate scan (`scan.rs`),
//! the SIMD batch and its assembly (`batch.rs`, `batch_assembly.rs`), the serial pass over
//! glued spheres and walls (`glued_and_walls.rs`), the pass's inputs and workspace
//! (`pass_data.rs`, `work.rs`), the fused end of step (`fused_end.rs`) and the kernel
//! timer of `bench --kernel` (`bench_timer.rs`). The law itself (kernels, parameters,
//! sub-models) is `contact`.

mod batch;
mod batch_assembly;
pub mod bench_timer;
pub mod forces;
pub mod fused_end;
mod glued_and_walls;
mod pass_data;
pub mod scan;
pub mod work;

use crate::contact::law_spec::LawSpec;
use crate::contact::with_law;
use crate::scene::resolve::Model;
use crate::state::State;
use crate::systems::broadphase::Lists;
use forces::ForceWork;

/// Evaluate all contacts with the law of `spec` (dispatch once per step to the
/// monomorphised loop of that law); with `end`, each block's end of step too, on its thread
/// ([`fused_end`]; not with `diag`).
pub fn evaluate(
    spec: LawSpec,
    st: &mut State,
    lists: &mut Lists,
    model: &Model,
    work: &mut ForceWork,
    diag: bool,
    end: Option<&fused_end::FusedEnd>,
) {
    with_law!(spec, L => forces::compute::<L>(st, lists, model, work, diag, end))
}
