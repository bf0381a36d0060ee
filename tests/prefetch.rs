//! The partner prefetch of the contact scan (`src/systems/prefetch.rs`) is a hint:
//! a run with it forced on must agree to the bit with a run with it forced off. Checked on
//! the quick chute, whose small force blocks (512 particles) give many cross-block partners,
//! whose prefetch offsets fall outside the block's force slices.

mod common;
use common::*;

#[test]
fn prefetching_partners_changes_no_bit() {
    let text = std::fs::read_to_string("scenes/quick.ron").unwrap();
    let mut a = sim(&text);
    let mut b = sim(&text);
    a.lists.prefetch = Some(false);
    b.lists.prefetch = Some(true);
    let steps = a.model.settle_steps + 1500;
    for _ in 0..steps {
        a.step_fused(false);
        b.step_fused(false);
    }
    // an unfused step last, so that F and τ hold this step's contact forces
    a.step(false);
    b.step(false);
    assert!(a.lists.rebuilds >= 3 && a.lists.ss.n_blocks() > 2);
    assert_same_particles(&a, &b);
}
