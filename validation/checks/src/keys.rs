//! The sizes a check scene sets: `[check]` keys, overridden by
//! `[check.quick]` in quick mode (falling back to `[check]`), and the patch
//! side (`mesh.side`, or `[check.quick].side` in quick mode). Every check's
//! `from_scene` reads its parameters through [`CheckKeys`].

use super::scene::CheckScene;
use super::spec::{CheckSpec, QuickCheckSpec};

/// A check scene read in full or quick mode.
pub(crate) struct CheckKeys<'a> {
    scene: &'a CheckScene,
    quick: bool,
}

impl<'a> CheckKeys<'a> {
    pub(crate) fn new(scene: &'a CheckScene, quick: bool) -> Self {
        CheckKeys { scene, quick }
    }

    fn check(&self) -> Option<&'a CheckSpec> {
        Some(&self.scene.check)
    }

    /// A size with a quick variant: quick mode takes `[check.quick]`, then
    /// `[check]`; full mode `[check]`; else `default`.
    pub(crate) fn size<T>(
        &self,
        full: impl Fn(&CheckSpec) -> Option<T>,
        quick: impl Fn(&QuickCheckSpec) -> Option<T>,
        default: T,
    ) -> T {
        let c = self.check();
        let from_quick = if self.quick {
            c.and_then(|c| quick(&c.quick))
        } else {
            None
        };
        from_quick.or_else(|| c.and_then(full)).unwrap_or(default)
    }

    /// A `[check]` value without a quick variant.
    pub(crate) fn value<T>(&self, key: impl Fn(&CheckSpec) -> Option<T>, default: T) -> T {
        self.check().and_then(key).unwrap_or(default)
    }

    /// The patch side: `[check.quick].side` in quick mode, `mesh.side`
    /// otherwise; else `default`.
    pub(crate) fn side(&self, default: usize) -> usize {
        if self.quick {
            self.check().and_then(|c| c.quick.side).unwrap_or(default)
        } else {
            self.scene.scene.mesh.side.unwrap_or(default)
        }
    }
}
