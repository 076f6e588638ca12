//! The bounded queues between the simulation thread and the writer thread: a mutex, two
//! condition variables and a ring preallocated at its capacity, so sending and
//! receiving never allocate, blocked or not. (crossbeam's channels allocate a waiter
//! context and grow a waiter list the first time a thread blocks on them, which showed up
//! as allocations in the simulation step; `tests/alloc.rs` counts them.)

use std::collections::VecDeque;
use std::sync::{Arc, Condvar, Mutex, MutexGuard, PoisonError};

struct Shared<T> {
    state: Mutex<State<T>>,
    /// Signalled when an item arrives or the sender goes.
    filled: Condvar,
    /// Signalled when room appears or the receiver goes.
    drained: Condvar,
}

struct State<T> {
    items: VecDeque<T>,
    capacity: usize,
    sender_gone: bool,
    receiver_gone: bool,
}

impl<T> Shared<T> {
    fn lock(&self) -> MutexGuard<'_, State<T>> {
        // A panic elsewhere leaves the queue consistent (every update is one call).
        self.state.lock().unwrap_or_else(PoisonError::into_inner)
    }
}

/// The sending end of a [`bounded`] queue.
pub struct Sender<T> {
    shared: Arc<Shared<T>>,
}

/// The receiving end of a [`bounded`] queue.
pub struct Receiver<T> {
    shared: Arc<Shared<T>>,
}

/// A queue of at most `capacity` (≥ 1) items between one sender and one receiver.
pub fn bounded<T>(capacity: usize) -> (Sender<T>, Receiver<T>) {
    let capacity = capacity.max(1);
    let shared = Arc::new(Shared {
        state: Mutex::new(State {
            items: VecDeque::with_capacity(capacity),
            capacity,
            sender_gone: false,
            receiver_gone: false,
        }),
        filled: Condvar::new(),
        drained: Condvar::new(),
    });
    (
        Sender {
            shared: shared.clone(),
        },
        Receiver { shared },
    )
}

impl<T> Sender<T> {
    /// Waits for room and appends `item`; gives it back if the receiver is gone.
    pub fn send(&self, item: T) -> Result<(), T> {
        let mut st = self.shared.lock();
        while st.items.len() >= st.capacity && !st.receiver_gone {
            st = self
                .shared
                .drained
                .wait(st)
                .unwrap_or_else(PoisonError::into_inner);
        }
        if st.receiver_gone {
            return Err(item);
        }
        // Within the preallocated capacity: no allocation.
        st.items.push_back(item);
        drop(st);
        self.shared.filled.notify_one();
        Ok(())
    }
}

impl<T> Drop for Sender<T> {
    fn drop(&mut self) {
        self.shared.lock().sender_gone = true;
        self.shared.filled.notify_all();
    }
}

impl<T> Receiver<T> {
    /// Waits for the next item; `None` once the queue is empty and the sender gone.
    pub fn recv(&self) -> Option<T> {
        let mut st = self.shared.lock();
        loop {
            if let Some(item) = st.items.pop_front() {
                drop(st);
                self.shared.drained.notify_one();
                return Some(item);
            }
            if st.sender_gone {
                return None;
            }
            st = self
                .shared
                .filled
                .wait(st)
                .unwrap_or_else(PoisonError::into_inner);
        }
    }

    /// The items until the sender is gone.
    pub fn iter(&self) -> impl Iterator<Item = T> + '_ {
        std::iter::from_fn(|| self.recv())
    }
}

impl<T> Drop for Receiver<T> {
    fn drop(&mut self) {
        self.shared.lock().receiver_gone = true;
        self.shared.drained.notify_all();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn items_arrive_in_order_across_threads_and_the_end_is_seen() {
        let (tx, rx) = bounded::<u32>(2);
        let writer = std::thread::spawn(move || rx.iter().collect::<Vec<_>>());
        for i in 0..1000 {
            tx.send(i).unwrap();
        }
        drop(tx);
        assert_eq!(writer.join().unwrap(), (0..1000).collect::<Vec<_>>());
    }

    #[test]
    fn a_send_to_a_dropped_receiver_gives_the_item_back() {
        let (tx, rx) = bounded::<u32>(1);
        tx.send(1).unwrap();
        drop(rx);
        // The queue is full and nobody will drain it: the send must not block.
        assert_eq!(tx.send(2), Err(2));
    }
}
