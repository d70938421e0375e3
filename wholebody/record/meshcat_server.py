"""Run meshcat's ZMQ/websocket server with its web server bound to 127.0.0.1 only.

meshcat 0.3's bridge binds ZMQ to 127.0.0.1 but calls ``tornado Application.listen(port)``
without an address, i.e. on every interface; this entry point pins the address first.
Started by :func:`wholebody.record.replay.start_local_server` as
``python -m wholebody.record.meshcat_server``.
"""

from __future__ import annotations

LOCALHOST = "127.0.0.1"


def main() -> None:
    import tornado.web

    listen = tornado.web.Application.listen

    def listen_on_localhost(self, port, address="", **kwargs):  # type: ignore[no-untyped-def]
        return listen(self, port, address=LOCALHOST, **kwargs)

    tornado.web.Application.listen = listen_on_localhost
    from meshcat.servers import zmqserver

    zmqserver.main()


if __name__ == "__main__":
    main()
