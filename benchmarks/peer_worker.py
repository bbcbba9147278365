"""One peer renderer in its own process, driven by :class:`peers.PeerProcess`.

    python benchmarks/peer_worker.py NAME WIDTH HEIGHT

Reads pickled ``(command, argument)`` pairs on stdin and answers each with a pickled
``(status, value)`` pair on the stdout it started with; status is "ok" or "error" (value:
a one-line reason). The libraries' own prints go to stderr, never into the replies.

Commands: ``load`` (a :class:`peer_scene.PeerScene`), ``render`` (-> the image), ``time``
(a frame count -> ms of each frame, render + read-back), ``poses`` (a list of 4x4 camera
world matrices -> ms of one frame from each, the camera moved before it; peers with
``set_camera_pose``), ``close``. The first reply,
unasked, is the peer's library version and device, or why it could not start.
"""

from __future__ import annotations

import os
import pickle
import sys


def serve(name: str, width: int, height: int, replies, requests) -> None:
    def reply(status: str, value=None) -> None:
        pickle.dump((status, value), replies, protocol=pickle.HIGHEST_PROTOCOL)
        replies.flush()

    from peers import PEERS, one_line, peer_class, peer_info, time_frames, time_poses

    reason = PEERS[name]()
    if reason:
        return reply("error", reason.removeprefix(f"{name}: "))
    try:
        peer = peer_class(name)(width, height)
        info = peer_info(name)
    except Exception as error:
        return reply("error", one_line(error))
    reply("ok", info)
    while True:
        try:
            command, argument = pickle.load(requests)
        except EOFError:
            break
        if command == "close":
            break
        try:
            if command == "load":
                value = peer.load(argument)
            elif command == "render":
                value = peer.render()
            elif command == "time":
                value = time_frames(peer.render, argument)
            elif command == "poses":
                value = time_poses(peer, argument)
            else:
                raise ValueError(f"unknown command {command!r}")
        except Exception as error:
            reply("error", one_line(error))
        else:
            reply("ok", value)
    peer.release()


def main() -> int:
    name, width, height = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
    replies = os.fdopen(os.dup(sys.stdout.fileno()), "wb")
    os.dup2(sys.stderr.fileno(), sys.stdout.fileno())  # C-level prints go to stderr too
    sys.stdout = sys.stderr
    serve(name, width, height, replies, sys.stdin.buffer)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
