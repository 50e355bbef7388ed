//! The one progress bar of the CLI: an indicatif bar on standard error
//! (hidden with `--quiet`, and by indicatif when standard error is not a
//! terminal) that receives the library's [`aag::progress::Progress`]
//! reports.

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

/// A progress bar counting `unit`s (images, views, data sets, …).
pub struct Bar(ProgressBar);

impl Bar {
    /// A bar of `total` units labelled `what` (hidden when `quiet`).
    pub fn new(quiet: bool, what: &str, total: u64, unit: &str) -> Bar {
        let pb = if quiet {
            ProgressBar::hidden()
        } else {
            ProgressBar::with_draw_target(Some(total), ProgressDrawTarget::stderr())
        };
        let template =
            format!("{{msg:>12}} [{{bar:40}}] {{pos}}/{{len}} {unit} ({{elapsed}}, eta {{eta}})");
        if let Ok(style) = ProgressStyle::with_template(&template) {
            pb.set_style(style.progress_chars("=> "));
        }
        pb.set_message(what.to_string());
        Bar(pb)
    }

    /// Relabels the bar (the count goes on).
    pub fn label(&self, what: &str) {
        self.0.set_message(what.to_string());
    }

    /// Removes the bar from the terminal.
    pub fn finish(self) {
        self.0.finish_and_clear();
    }
}

impl aag::progress::Progress for Bar {
    fn start(&self, what: &str, total: u64) {
        self.0.set_message(what.to_string());
        self.0.set_length(total);
        self.0.set_position(0);
    }

    fn tick(&self) {
        self.0.inc(1);
    }
}
