//! Panics as errors: [`catch`] runs a computation and turns a panic inside
//! it into an `Err("panic: …")`, so a bug in a check or a case is reported
//! (exit 1, or a recorded error) instead of aborting with exit 101. Used by
//! the sweep runner (per case) and the check scenes.

use std::panic::{catch_unwind, AssertUnwindSafe};

/// Runs `f`; a panic becomes `Err("panic: <message>")`.
///
/// The default panic hook still prints the panic's location to stderr.
/// `f` must not leave shared state half-updated for the caller to reuse
/// (the callers here only read their inputs).
pub fn catch<T, E: From<String>>(f: impl FnOnce() -> Result<T, E>) -> Result<T, E> {
    catch_unwind(AssertUnwindSafe(f))
        .unwrap_or_else(|p| Err(E::from(format!("panic: {}", message(&*p)))))
}

/// The message of a panic payload (`&str` or `String`).
fn message(p: &(dyn std::any::Any + Send)) -> String {
    p.downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| p.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "unknown panic".into())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn panics_become_errors_with_their_message() {
        assert_eq!(catch(|| Ok::<_, String>(3)), Ok(3));
        assert_eq!(
            catch(|| Err::<(), _>("no".to_string())),
            Err("no".to_string())
        );
        let e = catch::<(), String>(|| panic!("boom {}", 7)).unwrap_err();
        assert_eq!(e, "panic: boom 7");
        let e = catch::<(), String>(|| panic!("static")).unwrap_err();
        assert_eq!(e, "panic: static");
    }
}
