//! The one progress bar of long commands (`run`, `render`), on stderr when it is a terminal.
//!
//! It is drawn only from the thread that runs the command. Work spread over threads
//! (`skel_render::raster::par_map`) counts on the workers and reports on the calling thread:
//! the command holds stderr's lock while it runs, and a worker drawing would wait for that
//! lock while the command waits for the worker, for ever.

/// A progress bar, or nothing (not a terminal, or too little work to show).
pub struct Progress {
    bar: Option<indicatif::ProgressBar>,
    /// Not `Sync`: a `&Progress` cannot reach a worker thread, so only the command's own
    /// thread draws.
    _one_thread: std::marker::PhantomData<std::cell::Cell<()>>,
}

impl Progress {
    /// A bar for `total` steps of `what` (`rendering`), if `shown`.
    pub fn new(shown: bool, total: u64, what: &str) -> Progress {
        let bar = shown.then(|| {
            let bar = indicatif::ProgressBar::new(total);
            let template =
                format!("{{spinner}} {what} [{{bar:40}}] {{pos}}/{{len}} frames ({{per_sec}}, {{eta}} left)");
            bar.set_style(
                indicatif::ProgressStyle::with_template(&template)
                    .expect("a valid template")
                    .progress_chars("=> "),
            );
            bar
        });
        Progress {
            bar,
            _one_thread: std::marker::PhantomData,
        }
    }

    /// `done` steps of the total are done.
    pub fn set(&self, done: u64) {
        if let Some(bar) = &self.bar {
            bar.set_position(done);
        }
    }

    /// Removes the bar from the terminal.
    pub fn finish(self) {
        if let Some(bar) = self.bar {
            bar.finish_and_clear();
        }
    }
}
