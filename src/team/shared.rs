//! The helpers of the passes' shared workspace: [`Padded`], a value alone on its cache
//! lines (no false sharing between the threads' blocks), and [`SharedMut`], the raw pointer
//! through which the parts of a pass write disjoint ranges of one slice.

/// A value alone on its cache lines (128 B: two lines, for the adjacent-line prefetcher), for
/// per-block or per-thread workspace that different threads write in one pass: without the
/// padding, `Vec` headers of neighbouring blocks share a line and every push of one thread
/// invalidates the other's.
#[derive(Debug, Default, Clone)]
#[repr(align(128))]
pub struct Padded<T>(pub T);

/// A raw pointer the parts of a pass share to write disjoint ranges of one slice.
pub struct SharedMut<T>(*mut T);
impl<T> Clone for SharedMut<T> {
    fn clone(&self) -> Self {
        *self
    }
}
impl<T> Copy for SharedMut<T> {}
// SAFETY: only used through `slice`, whose callers guarantee disjoint ranges.
unsafe impl<T> Send for SharedMut<T> {}
unsafe impl<T> Sync for SharedMut<T> {}

impl<T> SharedMut<T> {
    pub fn new(s: &mut [T]) -> SharedMut<T> {
        SharedMut(s.as_mut_ptr())
    }

    /// The first element's address.
    pub fn as_ptr(self) -> *mut T {
        self.0
    }

    /// # Safety
    /// `[a, b)` must be in bounds of the slice this was made from, that slice must outlive
    /// the result, and no other live slice may overlap `[a, b)`.
    #[inline]
    #[allow(clippy::mut_from_ref)]
    pub unsafe fn slice<'a>(self, a: usize, b: usize) -> &'a mut [T] {
        unsafe { std::slice::from_raw_parts_mut(self.0.add(a), b - a) }
    }
}
