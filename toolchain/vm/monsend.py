#!/usr/bin/python3
"""Send one HMP command to QEMU's monitor socket and wait until it has run.
usage: monsend.py SOCKET COMMAND"""
import socket
import sys

s = socket.socket(socket.AF_UNIX)
s.settimeout(10)
s.connect(sys.argv[1])


def until_prompt():
    buf = b""
    while b"(qemu)" not in buf:
        chunk = s.recv(4096)
        if not chunk:
            raise SystemExit("monsend: monitor closed")
        buf += chunk


until_prompt()
s.sendall(sys.argv[2].encode() + b"\n")
until_prompt()  # prompt again: the command has been executed
s.close()
