"""A scripted OpenAI-compatible chat-completions server for tests.

It listens on 127.0.0.1 on a free port in a background thread, answers ``POST /v1/chat/completions``
from a script and records every request it received, so a test can drive any LLM-backed code path
(selection, description, fault injection) without the network::

    with ScriptedLLMServer(["The point I have selected is point number: 2. ..."]) as server:
        client = make_llm({"model": "scripted", "provider": "openai", "api_base": server.url})
        ...
        assert server.request_count == 1

A script is a reply, a list of replies (served in order) or a callable ``(ChatRequest) -> reply``.
A reply is a string (the assistant text) or a :class:`ScriptedReply`, which can also set an HTTP
status, a delay, a raw body or the token usage: enough to inject rate limits, server errors,
timeouts and malformed JSON.
"""

from __future__ import annotations

import json
import socket
import threading
import time
import uuid
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer
from typing import Any


@dataclass
class ScriptedReply:
    """One scripted answer.

    ``text`` is the assistant message; ``status`` an HTTP status (non-200 sends an OpenAI-style
    error body unless ``body`` is given); ``delay_s`` sleeps before answering (to provoke client
    timeouts); ``body`` sends these exact bytes/str instead of a JSON completion (malformed
    responses); ``usage`` overrides the token counts; ``headers`` adds response headers; ``drop``
    closes the connection without any answer.
    """

    text: str | None = ""
    status: int = 200
    delay_s: float = 0.0
    body: bytes | str | None = None
    usage: dict[str, int] | None = None
    headers: dict[str, str] = field(default_factory=dict)
    finish_reason: str = "stop"
    #: Close the connection without answering (after ``delay_s``): a dropped connection.
    drop: bool = False


@dataclass
class ChatRequest:
    """A request the server received."""

    method: str
    path: str
    headers: dict[str, str]  # names lower-cased
    body: Any  # parsed JSON, or the raw text when it was not JSON
    time: float

    @property
    def messages(self) -> list[dict[str, Any]]:
        return list(self.body.get("messages", [])) if isinstance(self.body, dict) else []

    @property
    def prompt_text(self) -> str:
        """All text content of the messages, joined (image parts are skipped)."""
        return "\n".join(_message_text(m) for m in self.messages)

    @property
    def last_user_text(self) -> str:
        users = [m for m in self.messages if m.get("role") == "user"]
        return _message_text(users[-1]) if users else ""


Reply = str | ScriptedReply
Script = Reply | Sequence[Reply] | Callable[[ChatRequest], Reply]


def _message_text(message: dict[str, Any]) -> str:
    content = message.get("content")
    if isinstance(content, str):
        return content
    if isinstance(content, list):
        return "\n".join(
            str(p.get("text", "")) for p in content if isinstance(p, dict) and p.get("type") == "text"
        )
    return ""


def _count_tokens(text: str) -> int:
    """A crude stand-in for a tokenizer: whitespace-separated words."""
    return len(text.split())


class ScriptedLLMServer:
    """OpenAI-compatible server answering from a script; see the module docstring.

    ``repeat_last``: when a list script runs out, keep serving its last reply (else answer 500
    "script exhausted"). ``model`` is the name reported in responses and ``/v1/models``.
    """

    def __init__(
        self, script: Script = "", *, repeat_last: bool = True, model: str = "scripted-model"
    ) -> None:
        self._script = script
        self._repeat_last = repeat_last
        self.model = model
        self._lock = threading.Lock()
        self._served = 0
        self.requests: list[ChatRequest] = []
        self._httpd: ThreadingHTTPServer | None = None
        self._thread: threading.Thread | None = None

    # -- lifecycle -------------------------------------------------------------------------------
    def start(self) -> "ScriptedLLMServer":
        if self._httpd is not None:
            return self
        handler = _make_handler(self)
        self._httpd = ThreadingHTTPServer(("127.0.0.1", 0), handler)
        self._httpd.daemon_threads = True
        self._thread = threading.Thread(
            target=self._httpd.serve_forever, kwargs={"poll_interval": 0.05}, name="scripted-llm", daemon=True
        )
        self._thread.start()
        return self

    def stop(self) -> None:
        if self._httpd is None:
            return
        self._httpd.shutdown()
        self._httpd.server_close()
        if self._thread is not None:
            self._thread.join(timeout=5)
        self._httpd = None
        self._thread = None

    def __enter__(self) -> "ScriptedLLMServer":
        return self.start()

    def __exit__(self, *exc: object) -> None:
        self.stop()

    # -- inspection ------------------------------------------------------------------------------
    @property
    def port(self) -> int:
        if self._httpd is None:
            raise RuntimeError("scripted LLM server is not running")
        return int(self._httpd.server_address[1])

    @property
    def base_url(self) -> str:
        """``http://127.0.0.1:PORT`` (no path)."""
        return f"http://127.0.0.1:{self.port}"

    @property
    def url(self) -> str:
        """The OpenAI-compatible API base, ``http://127.0.0.1:PORT/v1``."""
        return self.base_url + "/v1"

    @property
    def chat_requests(self) -> list[ChatRequest]:
        with self._lock:
            return [r for r in self.requests if r.path.rstrip("/").endswith("/chat/completions")]

    @property
    def request_count(self) -> int:
        """Number of chat-completion requests received."""
        return len(self.chat_requests)

    def set_script(self, script: Script) -> None:
        """Replace the script (and restart list scripts from their first reply)."""
        with self._lock:
            self._script = script
            self._served = 0

    def clear(self) -> None:
        with self._lock:
            self.requests.clear()

    # -- answering -------------------------------------------------------------------------------
    def _record(self, request: ChatRequest) -> None:
        with self._lock:
            self.requests.append(request)

    def _next_reply(self, request: ChatRequest) -> ScriptedReply:
        with self._lock:
            script = self._script
            index = self._served
            self._served += 1
        if callable(script):
            reply = script(request)
        elif isinstance(script, (str, ScriptedReply)):
            reply = script
        elif index < len(script):
            reply = script[index]
        elif self._repeat_last and len(script) > 0:
            reply = script[-1]
        else:
            return ScriptedReply(status=500, text="scripted server: script exhausted")
        if isinstance(reply, str):
            return ScriptedReply(text=reply)
        if isinstance(reply, ScriptedReply):
            return reply
        raise TypeError(
            f"scripted LLM server: a reply must be str or ScriptedReply, got {type(reply).__name__}"
        )

    def _completion_body(self, request: ChatRequest, reply: ScriptedReply) -> dict[str, Any]:
        text = reply.text or ""
        usage = reply.usage or {
            "prompt_tokens": _count_tokens(request.prompt_text),
            "completion_tokens": _count_tokens(text),
        }
        usage = {**usage, "total_tokens": usage.get("prompt_tokens", 0) + usage.get("completion_tokens", 0)}
        model = request.body.get("model", self.model) if isinstance(request.body, dict) else self.model
        return {
            "id": f"chatcmpl-{uuid.uuid4().hex[:16]}",
            "object": "chat.completion",
            "created": int(time.time()),
            "model": model,
            "choices": [
                {
                    "index": 0,
                    "message": {"role": "assistant", "content": text},
                    "finish_reason": reply.finish_reason,
                }
            ],
            "usage": usage,
        }


def _make_handler(server: ScriptedLLMServer) -> type[BaseHTTPRequestHandler]:
    class Handler(BaseHTTPRequestHandler):
        protocol_version = "HTTP/1.1"
        # Headers and body go out in two writes: with Nagle's algorithm on, the client's delayed
        # ACK holds the body back ~40 ms per request.
        disable_nagle_algorithm = True

        def log_message(self, format: str, *args: Any) -> None:  # keep test output quiet
            pass

        def _send(
            self, status: int, payload: bytes | str | dict, headers: dict[str, str] | None = None
        ) -> None:
            if isinstance(payload, dict):
                data = json.dumps(payload).encode()
            elif isinstance(payload, str):
                data = payload.encode()
            else:
                data = payload
            self.send_response(status)
            self.send_header("Content-Type", "application/json")
            self.send_header("Content-Length", str(len(data)))
            for k, v in (headers or {}).items():
                self.send_header(k, v)
            self.end_headers()
            try:
                self.wfile.write(data)
            except (BrokenPipeError, ConnectionResetError):  # the client gave up (timeout tests)
                pass

        def _read_request(self) -> ChatRequest:
            length = int(self.headers.get("Content-Length") or 0)
            raw = self.rfile.read(length).decode("utf-8", errors="replace") if length else ""
            try:
                body: Any = json.loads(raw) if raw else {}
            except json.JSONDecodeError:
                body = raw
            return ChatRequest(
                method=self.command,
                path=self.path,
                headers={k.lower(): v for k, v in self.headers.items()},
                body=body,
                time=time.time(),
            )

        def do_GET(self) -> None:  # noqa: N802 (http.server naming)
            request = self._read_request()
            server._record(request)
            path = self.path.rstrip("/")
            if path in ("/health", "/v1/health"):
                self._send(200, {"status": "ok"})
            elif path in ("/v1/models", "/models"):
                self._send(200, {"object": "list", "data": [{"id": server.model, "object": "model"}]})
            else:
                self._send(404, {"error": {"message": f"no route {self.path}", "type": "not_found"}})

        def do_POST(self) -> None:  # noqa: N802
            request = self._read_request()
            server._record(request)
            if not self.path.rstrip("/").endswith("/chat/completions"):
                self._send(404, {"error": {"message": f"no route {self.path}", "type": "not_found"}})
                return
            try:
                reply = server._next_reply(request)
            except Exception as e:  # a broken script must show up as a server error, not hang
                self._send(
                    500,
                    {"error": {"message": f"script raised {type(e).__name__}: {e}", "type": "server_error"}},
                )
                return
            if reply.delay_s > 0:
                time.sleep(reply.delay_s)
            if reply.drop:
                self.close_connection = True
                try:
                    self.connection.shutdown(socket.SHUT_RDWR)
                except OSError:
                    pass
                return
            if reply.body is not None:
                self._send(reply.status, reply.body, reply.headers)
            elif reply.status != 200:
                err = {
                    "error": {
                        "message": reply.text or f"scripted error {reply.status}",
                        "type": "scripted_error",
                        "code": reply.status,
                    }
                }
                self._send(reply.status, err, reply.headers)
            else:
                self._send(200, server._completion_body(request, reply), reply.headers)

    return Handler
