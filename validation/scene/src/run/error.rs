//! What running a scene can fail with ([`RunError`]), by what failed: the
//! scene's inputs (its mesh, its start, its model — bad input: the CLI
//! exits 2 and writes nothing), the computation, the outputs, a
//! checkpoint. The messages are the ones users see; the variant says
//! which kind of failure it is ([`RunError::is_input`]).

/// A failed scene run.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RunError {
    /// The mesh cannot be built from the scene (a strip size, a mesh file,
    /// a mesh the model cannot carry).
    #[error("{0}")]
    Mesh(String),
    /// The start cannot be built (a start file, a shape that does not fit
    /// the mesh, an initial shape of the wrong size).
    #[error("{0}")]
    Start(String),
    /// The model cannot be built (its moduli, its terms, a model kind this
    /// run does not take).
    #[error("{0}")]
    Model(String),
    /// The computation failed (a panic inside, the Hessian's modes).
    #[error("{0}")]
    Compute(String),
    /// An output file or directory could not be written.
    #[error("{0}")]
    Output(String),
    /// A checkpoint could not be read, matched or written.
    #[error("{0}")]
    Checkpoint(String),
}

impl RunError {
    /// Whether the scene's input is at fault (its mesh, start or model):
    /// nothing was computed, and the CLI exits 2.
    pub fn is_input(&self) -> bool {
        matches!(
            self,
            RunError::Mesh(_) | RunError::Start(_) | RunError::Model(_)
        )
    }
}

/// Callers that report errors as text (a sweep case, a check) take the
/// message.
impl From<RunError> for String {
    fn from(e: RunError) -> String {
        e.to_string()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::run::prepare;

    fn scene_with(dir: &std::path::Path, mesh: &str, start: &str) -> crate::Scene {
        let text = format!(
            "name = \"t\"\n[mesh]\n{mesh}\n[start]\n{start}\n[model]\nstretchability = 1e-3\n[minimiser]\nmethod = \"none\"\n"
        );
        let file = dir.join("t.toml");
        std::fs::write(&file, text).unwrap();
        crate::load(file.to_str().unwrap(), &[]).unwrap().0
    }

    #[test]
    fn a_run_error_says_which_input_failed() {
        // a mesh file that is no mesh is the mesh's failure, a start file
        // that is none the start's: both are input (exit 2), with the
        // messages naming the key
        let dir = tempfile::tempdir().unwrap();
        let junk = dir.path().join("junk.vtu");
        std::fs::write(&junk, "not a mesh").unwrap();
        let junk = junk.to_str().unwrap();
        let s = scene_with(
            dir.path(),
            &format!("kind = \"file\"\npath = \"{junk}\""),
            "shape = \"file\"\npath = \"x.vtu\"",
        );
        match prepare(&s, None, true) {
            Err(e @ RunError::Mesh(_)) => {
                assert!(
                    e.is_input() && e.to_string().starts_with("mesh.path"),
                    "{e}"
                )
            }
            other => panic!("{:?}", other.err()),
        }
        let s = scene_with(
            dir.path(),
            "kind = \"mobius\"\naspect_ratio = 6.283185307179586\nrows = 2",
            &format!("shape = \"file\"\npath = \"{junk}\""),
        );
        match prepare(&s, None, true) {
            Err(e @ RunError::Start(_)) => {
                assert!(
                    e.is_input() && e.to_string().starts_with("start.path"),
                    "{e}"
                )
            }
            other => panic!("{:?}", other.err()),
        }
        assert!(!RunError::Output("x".into()).is_input());
        assert!(!RunError::Compute("x".into()).is_input());
    }
}
