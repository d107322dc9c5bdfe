//! What the page waits for from its worker: the latest request of each job. A reply is taken only
//! when it answers one of them, so that the answer to a request the page has moved past (a new
//! clip was loaded, another training started, Compare ran again) never reaches the page.

use super::{FromWorker, Id, Reply};

/// What a request is for; the page waits for at most one request of each.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Job {
    /// The worker looks for its device.
    Start,
    /// The model the page generates from: a training, or a model file being loaded.
    Model,
    Generate,
    Compare,
    Variations,
    Pyramid,
}

#[derive(Debug, Default)]
pub struct Waiting {
    last: Id,
    open: Vec<(Job, Id)>,
}

/// A message from the worker, sorted.
#[derive(Debug, PartialEq)]
pub enum Incoming {
    /// The answer to the `job` request `id`, which the page waits for.
    Answer { job: Job, id: Id, reply: Reply },
    /// The worker's own word (it crashed, or could not read a message).
    Notice(Reply),
    /// The answer to a request the page no longer waits for: dropped.
    Stale,
}

impl Waiting {
    /// An id for a request that nothing answers (Cancel).
    pub fn issue(&mut self) -> Id {
        self.last += 1;
        self.last
    }

    /// An id for a new `job` request: from now on, answers to the one before it are stale.
    pub fn send(&mut self, job: Job) -> Id {
        let id = self.issue();
        self.forget(job);
        self.open.push((job, id));
        id
    }

    /// Stops waiting for `job`: its answer, when it comes, is stale.
    pub fn forget(&mut self, job: Job) {
        self.open.retain(|&(j, _)| j != job);
    }

    /// Stops waiting for anything (the worker is gone); ids go on counting.
    pub fn forget_all(&mut self) {
        self.open.clear();
    }

    /// The `job` request the page waits for.
    pub fn id(&self, job: Job) -> Option<Id> {
        self.open.iter().find(|&&(j, _)| j == job).map(|&(_, id)| id)
    }

    pub fn is_waiting(&self, job: Job) -> bool {
        self.id(job).is_some()
    }

    /// Sorts `message`; a reply that ends its request closes it.
    pub fn sort(&mut self, message: FromWorker) -> Incoming {
        let Some(id) = message.id else { return Incoming::Notice(message.reply) };
        let Some(at) = self.open.iter().position(|&(_, open)| open == id) else { return Incoming::Stale };
        let job = self.open[at].0;
        if message.reply.ends_request() {
            self.open.remove(at);
        }
        Incoming::Answer { job, id, reply: message.reply }
    }
}

#[cfg(test)]
mod tests {
    use super::super::tests::progress;
    use super::*;

    fn trained() -> Reply {
        Reply::Trained { levels: 2, note: "cancelled: the levels trained so far are used".into(), bytes: vec![1] }
    }

    #[test]
    fn a_training_the_page_moved_past_is_dropped_when_it_ends() {
        let mut waiting = Waiting::default();
        let old = waiting.send(Job::Model);
        // A new clip: the page cancels the training and stops waiting for it.
        let cancel = waiting.issue();
        waiting.forget(Job::Model);
        assert_ne!(cancel, old);
        assert_eq!(waiting.sort(FromWorker::answer(old, progress())), Incoming::Stale);
        assert_eq!(waiting.sort(FromWorker::answer(old, trained())), Incoming::Stale);
        // The next training's answers come through, progress first and the model last.
        let new = waiting.send(Job::Model);
        let answer = |reply| Incoming::Answer { job: Job::Model, id: new, reply };
        assert_eq!(waiting.sort(FromWorker::answer(new, progress())), answer(progress()));
        assert!(waiting.is_waiting(Job::Model), "progress leaves the training open");
        assert_eq!(waiting.sort(FromWorker::answer(new, trained())), answer(trained()));
        assert!(!waiting.is_waiting(Job::Model));
        assert_eq!(waiting.sort(FromWorker::answer(new, trained())), Incoming::Stale, "answered once");
    }

    #[test]
    fn a_new_request_of_a_job_makes_the_one_before_stale() {
        let mut waiting = Waiting::default();
        let start = waiting.send(Job::Start);
        let first = waiting.send(Job::Compare);
        let generate = waiting.send(Job::Generate);
        let second = waiting.send(Job::Compare);
        assert_eq!(waiting.id(Job::Compare), Some(second));
        let compared = || Reply::Compared { frames: 9, rows: Vec::new() };
        assert_eq!(waiting.sort(FromWorker::answer(first, compared())), Incoming::Stale);
        assert!(matches!(waiting.sort(FromWorker::answer(second, compared())), Incoming::Answer { job: Job::Compare, .. }));
        // Other jobs are not touched.
        let failed = Reply::Failed { message: "too long".into() };
        let answer = Incoming::Answer { job: Job::Generate, id: generate, reply: failed.clone() };
        assert_eq!(waiting.sort(FromWorker::answer(generate, failed)), answer);
        let device = Reply::Device { label: "CPU".into() };
        let answer = Incoming::Answer { job: Job::Start, id: start, reply: device.clone() };
        assert_eq!(waiting.sort(FromWorker::answer(start, device)), answer);
    }

    #[test]
    fn variations_are_waited_for_apart_from_a_generation() {
        let mut waiting = Waiting::default();
        let crowd = waiting.send(Job::Variations);
        let generate = waiting.send(Job::Generate);
        assert_eq!(waiting.id(Job::Variations), Some(crowd), "a generation leaves the crowd coming");
        let varied = Reply::Varied { frames: 9, structure: 0, variations: Vec::new() };
        let answer = Incoming::Answer { job: Job::Variations, id: crowd, reply: varied.clone() };
        assert_eq!(waiting.sort(FromWorker::answer(crowd, varied.clone())), answer);
        assert!(waiting.is_waiting(Job::Generate));
        // A new model: the crowd asked of the old one is dropped.
        let again = waiting.send(Job::Variations);
        waiting.forget(Job::Variations);
        assert_eq!(waiting.sort(FromWorker::answer(again, varied)), Incoming::Stale);
        assert_eq!(waiting.id(Job::Generate), Some(generate));
    }

    #[test]
    fn the_pyramid_is_waited_for_apart_from_the_crowd() {
        let mut waiting = Waiting::default();
        let crowd = waiting.send(Job::Variations);
        let first = waiting.send(Job::Pyramid);
        let second = waiting.send(Job::Pyramid);
        let levels = Reply::Levels { seed: 3, levels: Vec::new() };
        assert_eq!(waiting.sort(FromWorker::answer(first, levels.clone())), Incoming::Stale, "asked again: the first is dropped");
        let answer = Incoming::Answer { job: Job::Pyramid, id: second, reply: levels.clone() };
        assert_eq!(waiting.sort(FromWorker::answer(second, levels)), answer);
        assert!(!waiting.is_waiting(Job::Pyramid));
        assert_eq!(waiting.id(Job::Variations), Some(crowd), "the pyramid leaves the crowd coming");
    }

    #[test]
    fn notices_always_come_through_and_ids_outlive_a_restart() {
        let mut waiting = Waiting::default();
        let before = waiting.send(Job::Generate);
        let crashed = Reply::Crashed { message: "panicked at …".into() };
        assert_eq!(waiting.sort(FromWorker::notice(crashed.clone())), Incoming::Notice(crashed));
        waiting.forget_all();
        assert_eq!(waiting.sort(FromWorker::answer(before, trained())), Incoming::Stale);
        let after = waiting.send(Job::Generate);
        assert!(after > before, "a restarted worker's answers never pass for the old one's");
    }
}
