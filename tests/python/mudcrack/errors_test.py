"""Tests for python/mudcrack/errors.py: each gRPC status maps to its exception class (and the built-in
it specialises), the server's message is kept, BadRequest field violations are read from the
grpc-status-details-bin trailer, and the CLI's hints are added for no token and no server."""
from __future__ import annotations

import grpc
import pytest
from google.rpc import error_details_pb2, status_pb2

from mudcrack import (AuthenticationError, FailedPreconditionError, InvalidArgumentError, MudcrackError,
                      NotFoundError, QuotaExceededError, UnavailableError)
from mudcrack.errors import from_rpc_error


class FakeRpcError(grpc.RpcError):
    def __init__(self, code: grpc.StatusCode, details: str, trailers=()) -> None:
        self._code, self._details, self._trailers = code, details, trailers

    def code(self) -> grpc.StatusCode:
        return self._code

    def details(self) -> str:
        return self._details

    def trailing_metadata(self):
        return self._trailers


@pytest.mark.parametrize("code, cls, builtin", [
    (grpc.StatusCode.INVALID_ARGUMENT, InvalidArgumentError, ValueError),
    (grpc.StatusCode.NOT_FOUND, NotFoundError, LookupError),
    (grpc.StatusCode.UNAUTHENTICATED, AuthenticationError, PermissionError),
    (grpc.StatusCode.RESOURCE_EXHAUSTED, QuotaExceededError, MudcrackError),
    (grpc.StatusCode.FAILED_PRECONDITION, FailedPreconditionError, MudcrackError),
    (grpc.StatusCode.UNAVAILABLE, UnavailableError, ConnectionError),
    (grpc.StatusCode.INTERNAL, MudcrackError, Exception),
])
def test_each_status_maps_to_its_class_keeping_the_servers_message(code, cls, builtin) -> None:
    e = from_rpc_error(FakeRpcError(code, "the server's words"), "cancel 7")
    assert type(e) is cls and isinstance(e, builtin)
    assert e.code is code
    assert e.message.startswith("cancel 7: the server's words")
    assert str(e).startswith(f"{code.name}: cancel 7: the server's words")


def test_field_violations_come_from_the_status_details_trailer() -> None:
    bad = error_details_pb2.BadRequest()
    v = bad.field_violations.add()
    v.field, v.description = "hydraulics.n", "must be in (1, 20] (got 0.5)"
    status = status_pb2.Status(code=3, message="1 invalid field")
    status.details.add().Pack(bad)
    e = from_rpc_error(FakeRpcError(grpc.StatusCode.INVALID_ARGUMENT, "1 invalid field",
                                    (("grpc-status-details-bin", status.SerializeToString()),)))
    assert e.violations == [("hydraulics.n", "must be in (1, 20] (got 0.5)")]
    assert "hydraulics.n: must be in (1, 20] (got 0.5)" in str(e)  # listed when the message does not


def test_hints_say_there_is_no_token_or_no_server() -> None:
    e = from_rpc_error(FakeRpcError(grpc.StatusCode.UNAUTHENTICATED, "missing token"), had_token=False)
    assert "no token: pass token=, set MUDCRACK_TOKEN" in str(e)
    e = from_rpc_error(FakeRpcError(grpc.StatusCode.UNAVAILABLE, "connection refused"), server="127.0.0.1:1")
    assert "(is mudcrackd running at 127.0.0.1:1?)" in str(e)
