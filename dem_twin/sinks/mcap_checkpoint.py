"""An MCAP file that is complete on disk at every checkpoint, whatever ends its writer.

``mcap.writer.Writer`` writes into a ``CheckpointFile``, its output stream. The file holds
what the writer writes in memory and indexes the records as they pass (``DataIndex``: the
schemas, channels, statistics and the chunk, attachment and metadata indexes that a summary
section lists, as a reader of the data section finds them). ``checkpoint`` puts the new
records on disk followed by a provisional trailer built from that index (data end, summary,
footer, magic), in one write that starts where the previous trailer did, and fsyncs. Until
the next checkpoint the file on disk is the MCAP as of this one: a process killed with
SIGKILL leaves it, and loses only what was written after it. The writer's own ``finish``
writes the final trailer, which ``close`` puts in place of the provisional one.

Nothing here reaches into the writer: the stream sees only the bytes the MCAP format defines,
read and written with mcap's public records (``mcap.records``, ``mcap.stream_reader``), so
the file stays correct whatever the writer keeps inside. The provisional trailer is laid out
as ``Writer.finish`` lays out its own (tests/sinks/test_mcap_record.py compares the bytes).
"""

import os
import struct
import zlib
from io import BytesIO
from pathlib import Path

from mcap.data_stream import ReadDataStream, RecordBuilder
from mcap.opcode import Opcode
from mcap.records import (
    Attachment,
    AttachmentIndex,
    Channel,
    Chunk,
    ChunkIndex,
    DataEnd,
    Footer,
    McapRecord,
    Message,
    MessageIndex,
    Metadata,
    MetadataIndex,
    Schema,
    Statistics,
    SummaryOffset,
)
from mcap.stream_reader import breakup_chunk

MAGIC_SIZE = 8
RECORD_PREFIX = struct.Struct("<BQ")  # opcode, length of the record's content
FOOTER_PREFIX = struct.Struct("<BQQQ")  # what the footer's CRC covers after the summary


def _bytes(record: McapRecord) -> bytes:
    builder = RecordBuilder()
    record.write(builder)
    return builder.end()


class DataIndex:
    """What a summary section lists about a data section, gathered from its records in the
    order they are written (``add``), and the trailer that closes the data section there
    (``trailer``). Indexes are kept serialized, so a trailer costs a copy, not a rebuild."""

    def __init__(self):
        self.magic = b""
        """The file's opening magic, which closes it too [8 bytes]."""
        self.crc = 0
        """CRC-32 of the data section so far (magic and records)."""
        self.ended = False
        """A data end record has passed: what follows is the writer's own trailer."""
        self.statistics = Statistics(
            message_count=0,
            schema_count=0,
            channel_count=0,
            attachment_count=0,
            metadata_count=0,
            chunk_count=0,
            message_start_time=0,
            message_end_time=0,
            channel_message_counts={},
        )
        self.schemas, self.channels = set(), set()
        kept = (Opcode.SCHEMA, Opcode.CHANNEL, Opcode.CHUNK_INDEX)
        kept += (Opcode.ATTACHMENT_INDEX, Opcode.METADATA_INDEX)
        self._groups = {opcode: bytearray() for opcode in kept}  # records, serialized
        # The last chunk's index, open while its message index records may follow it.
        self._chunk: ChunkIndex | None = None
        self._pending = bytearray()  # the start of a record not yet complete
        self._offset = 0  # file offset of _pending[0]

    def add(self, data: bytes) -> None:
        """Index ``data``, the next bytes of the file (any split into calls)."""
        if self.ended:
            return
        self.crc = zlib.crc32(data, self.crc)
        self._pending += data
        start = 0
        if not self.magic:
            if len(self._pending) < MAGIC_SIZE:
                return
            self.magic, start = bytes(self._pending[:MAGIC_SIZE]), MAGIC_SIZE
        while len(self._pending) - start >= RECORD_PREFIX.size and not self.ended:
            opcode, length = RECORD_PREFIX.unpack_from(self._pending, start)
            end = start + RECORD_PREFIX.size + length
            if end > len(self._pending):
                break
            body = ReadDataStream(BytesIO(self._pending[start + RECORD_PREFIX.size : end]))
            self._record(opcode, body, length, self._offset + start, end - start)
            start = end
        del self._pending[:start]
        self._offset += start

    def _record(self, opcode: int, body: ReadDataStream, length: int, offset: int, size: int):
        """One record of the data section, ``size`` bytes at ``offset`` in the file."""
        if opcode == Opcode.MESSAGE_INDEX and self._chunk is not None:
            channel = MessageIndex.read(body).channel_id
            self._chunk.message_index_offsets[channel] = offset
            self._chunk.message_index_length += size
            return
        self._close_chunk()
        if opcode == Opcode.CHUNK:
            chunk = Chunk.read(body)
            self.statistics.chunk_count += 1
            self._chunk = ChunkIndex(
                message_start_time=chunk.message_start_time,
                message_end_time=chunk.message_end_time,
                chunk_start_offset=offset,
                chunk_length=size,
                message_index_offsets={},
                message_index_length=0,
                compression=chunk.compression,
                compressed_size=len(chunk.data),
                uncompressed_size=chunk.uncompressed_size,
            )
            for record in breakup_chunk(chunk):
                self._content(record)
        elif opcode == Opcode.ATTACHMENT:
            a = Attachment.read(body)
            self.statistics.attachment_count += 1
            index = AttachmentIndex(
                offset=offset,
                length=size,
                create_time=a.create_time,
                log_time=a.log_time,
                data_size=len(a.data),
                name=a.name,
                media_type=a.media_type,
            )
            self._groups[Opcode.ATTACHMENT_INDEX] += _bytes(index)
        elif opcode == Opcode.METADATA:
            self.statistics.metadata_count += 1
            index = MetadataIndex(offset=offset, length=size, name=Metadata.read(body).name)
            self._groups[Opcode.METADATA_INDEX] += _bytes(index)
        elif opcode == Opcode.SCHEMA:
            self._content(Schema.read(body))
        elif opcode == Opcode.CHANNEL:
            self._content(Channel.read(body))
        elif opcode == Opcode.MESSAGE:
            self._content(Message.read(body, length))
        elif opcode == Opcode.DATA_END:
            self.ended = True

    def _content(self, record: McapRecord) -> None:
        """A schema, channel or message, inside a chunk or not."""
        s = self.statistics
        if isinstance(record, Message):
            s.message_start_time = (
                record.log_time
                if s.message_count == 0
                else min(s.message_start_time, record.log_time)
            )
            s.message_end_time = max(s.message_end_time, record.log_time)
            counts = s.channel_message_counts
            counts[record.channel_id] = counts.get(record.channel_id, 0) + 1
            s.message_count += 1
        elif isinstance(record, Schema) and record.id not in self.schemas:
            self.schemas.add(record.id)
            s.schema_count += 1
            self._groups[Opcode.SCHEMA] += _bytes(record)
        elif isinstance(record, Channel) and record.id not in self.channels:
            self.channels.add(record.id)
            s.channel_count += 1
            self._groups[Opcode.CHANNEL] += _bytes(record)

    def _close_chunk(self) -> None:
        if self._chunk is not None:
            self._groups[Opcode.CHUNK_INDEX] += _bytes(self._chunk)
            self._chunk = None

    def trailer(self, start: int) -> bytes:
        """Data end, summary, footer and magic for the data section indexed so far, which
        ends at file offset ``start``: with them the file is a complete MCAP."""
        data_end = _bytes(DataEnd(data_section_crc=self.crc))
        summary_start = start + len(data_end)
        chunks = self._groups[Opcode.CHUNK_INDEX]
        if self._chunk is not None:
            chunks = chunks + _bytes(self._chunk)
        groups = [
            (Opcode.SCHEMA, self._groups[Opcode.SCHEMA]),
            (Opcode.CHANNEL, self._groups[Opcode.CHANNEL]),
            (Opcode.STATISTICS, _bytes(self.statistics)),
            (Opcode.CHUNK_INDEX, chunks),
            (Opcode.ATTACHMENT_INDEX, self._groups[Opcode.ATTACHMENT_INDEX]),
            (Opcode.METADATA_INDEX, self._groups[Opcode.METADATA_INDEX]),
        ]
        summary, offsets = bytearray(), bytearray()
        for opcode, data in groups:
            group = SummaryOffset(
                group_opcode=opcode,
                group_start=summary_start + len(summary),
                group_length=len(data),
            )
            offsets += _bytes(group)
            summary += data
        offsets_start = summary_start + len(summary)
        summary += offsets
        footer = FOOTER_PREFIX.pack(Opcode.FOOTER, 8 + 8 + 4, summary_start, offsets_start)
        crc = zlib.crc32(footer, zlib.crc32(summary))
        footer = Footer(
            summary_start=summary_start, summary_offset_start=offsets_start, summary_crc=crc
        )
        return data_end + bytes(summary) + _bytes(footer) + self.magic


class CheckpointFile:
    """The output stream of an ``mcap.writer.Writer`` (``write``, ``tell``, ``flush``) that
    reaches the disk only at checkpoints, each time as a complete MCAP (module docstring)."""

    def __init__(self, path: str | Path):
        self.path = Path(path)
        self.index = DataIndex()
        self.saved = 0
        """Bytes of the data section on disk, where the provisional trailer starts."""
        self._fd = os.open(self.path, os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o644)
        self._size = 0  # of the file on disk [bytes]
        self._new = bytearray()  # written since the last checkpoint

    def write(self, data: bytes) -> int:
        self.index.add(data)
        self._new += data
        return len(data)

    def tell(self) -> int:
        return self.saved + len(self._new)

    def flush(self) -> None:
        """Nothing: data reaches the disk at the next checkpoint, with a trailer."""

    def checkpoint(self) -> bool:
        """Put what was written since the last checkpoint on disk, then a provisional
        trailer, in one write over the previous trailer, and fsync. False (and nothing
        written) when there was nothing new."""
        if not self._new and self._size:
            return False
        self._write_at(self.saved, bytes(self._new) + self.index.trailer(self.tell()))
        self.saved += len(self._new)
        self._new.clear()
        return True

    def close(self) -> None:
        """Put the writer's final trailer (``Writer.finish``) in place of the provisional
        one, fsync and close."""
        self._write_at(self.saved, bytes(self._new))
        self.saved += len(self._new)
        self._new.clear()
        os.close(self._fd)

    def _write_at(self, offset: int, data: bytes) -> None:
        view, done = memoryview(data), 0
        while done < len(data):  # one call unless the kernel writes less
            done += os.pwrite(self._fd, view[done:], offset + done)
        if offset + len(data) < self._size:
            os.ftruncate(self._fd, offset + len(data))
        self._size = offset + len(data)
        os.fsync(self._fd)
